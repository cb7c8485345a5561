"""A MuJoCo render of a marker scene, for tests and benchmarks of the perception: no camera needed.

``MarkerScene`` builds a small model of its own (``MjSpec``): a table (its top is the plane z = 0 of the
robot base, as in ``ahead.sim``) with a mild texture, each object of a ``MarkerLayout`` as a cuboid at a
given pose ``T_base_Or`` (its right-handed body frame in the robot base, ``transforms``), optionally the
ChArUco board and some occluding boxes. Each marker is a thin plate whose texture is the ArUco marker
(``cv2.aruco.generateImageMarker``) inside a white quiet zone of one cell (clipped to the face), mapped by
explicit texture coordinates so that the black square's corners are exactly ``MarkerLayout.corners_rh``
(OpenCV's corner order TL, TR, BR, BL). The plates' fronts lie in the cuboid's nominal faces and the box
itself is drawn ``BOX_INSET_M`` smaller on every side, so there is no depth fighting and no offset (a
plate 0.2 mm proud of its face moved the corners by up to 0.7 px at 0.3 m).

The camera is an ideal pinhole at any pose ``T_base_cam`` (OpenCV's convention: x right, y down,
z forward); ``intrinsics()`` gives its K. MuJoCo's frustum is symmetric about the optical axis and its
pixel (i, j) covers [i, i + 1] x [j, j + 1] in window coordinates, while OpenCV puts pixel i's *centre*
at coordinate i: so the principal point is ((w - 1) / 2, (h - 1) / 2), not (w / 2, h / 2), and
fx = fy = (h / 2) / tan(fovy / 2). ``tests/perception/test_render.py`` checks detected corners against
``cv2.projectPoints`` of the layout's corners (median error well under 0.5 px).

The board is drawn in OpenCV's own board frame, the frame of ``CharucoBoard.getObjPoints()`` and
``getChessboardCorners()``: its origin is the outer top-left corner of the printed board, x along the
first row, y *down* the printed page, so z points into the board (down into the table when the board
lies printed side up). ``board_pose`` is T_base_board of that frame.

Lighting is even (the headlight only: no shadows, no reflections). The scene makes its own OpenGL
context, from ``MUJOCO_GL`` (``egl`` when unset: headless, Mesa's llvmpipe works; or ``osmesa``), so it
renders whatever backend ``mujoco`` picked when it was first imported; where none works, the constructor
raises a ``PerceptionError`` saying so. (It also sets ``MUJOCO_GL=egl`` when unset if it is the first to
import ``mujoco``, so that the process's other renderers agree.)
"""

from __future__ import annotations

import gc
import math
import os
import sys
from collections.abc import Iterable, Mapping, Sequence
from typing import Any, Final, NamedTuple

if "mujoco" not in sys.modules:
    os.environ.setdefault("MUJOCO_GL", "egl")

import cv2
import mujoco
import numpy as np
import numpy.typing as npt

from ahead.core.geometry import FloatArray
from ahead.errors import PerceptionError
from ahead.perception.aruco import charuco_board, dictionary
from ahead.perception.intrinsics import Intrinsics
from ahead.perception.layout import MarkerLayout, MarkerSpec, ObjectMarkers
from ahead.perception.transforms import look_at  # re-exported: the renders' camera poses

__all__ = [
    "BOX_INSET_M",
    "MarkerScene",
    "Occluder",
    "box_extents_rh",
    "look_at",
    "pinhole_intrinsics",
    "rig_layout",
]

BOX_INSET_M: Final = 0.0002  # the box drawn this much inside its faces (well above depth precision)
_PLATE_DEPTH_M: Final = 0.0005  # how far a marker plate reaches behind its face (hidden in the box)
_CELL_PX: Final = 16  # texture pixels per marker cell
_BOARD_PX_PER_M: Final = 4000  # ChArUco board texture resolution (0.25 mm a pixel)
_BOARD_MARGIN_M: Final = 0.01  # white paper around the printed board
_OPENCV_TO_MUJOCO_CAM: Final = np.diag([1.0, -1.0, -1.0])  # OpenCV camera axes -> MuJoCo's (y up, -z view)
_CAMERA: Final = "cam"
_BOX_RGBAS: Final = (
    (0.85, 0.25, 0.25, 1.0),
    (0.25, 0.4, 0.85, 1.0),
    (0.3, 0.7, 0.35, 1.0),
    (0.9, 0.8, 0.25, 1.0),
    (0.25, 0.8, 0.85, 1.0),
    (0.6, 0.6, 0.6, 1.0),
    (0.75, 0.45, 0.2, 1.0),
    (0.6, 0.35, 0.75, 1.0),
    (0.45, 0.6, 0.3, 1.0),
    (0.8, 0.5, 0.6, 1.0),
)


class Occluder(NamedTuple):
    """A box that hides what is behind it: its centre's pose in the robot base and its full extents
    along its own x, y, z (m)."""

    pose: FloatArray
    size: tuple[float, float, float]


def box_extents_rh(size_unity: Sequence[float]) -> tuple[float, float, float]:
    """An object's extents along its right-handed body axes (x_r = z_u, y_r = -x_u, z_r = y_u)."""
    sx, sy, sz = (float(v) for v in size_unity)
    return (sz, sx, sy)


def pinhole_intrinsics(image_size: tuple[int, int], fovy_deg: float) -> Intrinsics:
    """K of a MuJoCo camera of vertical field of view ``fovy_deg`` rendering ``image_size`` (w, h), in
    OpenCV's pixel convention (pixel i's centre at i): f = (h / 2) / tan(fovy / 2), c = ((w - 1) / 2,
    (h - 1) / 2), no distortion."""
    w, h = (int(v) for v in image_size)
    f = (h / 2) / math.tan(math.radians(fovy_deg) / 2)
    return Intrinsics.pinhole(f, f, (w - 1) / 2, (h - 1) / 2, (w, h))


def rig_layout(
    sizes: Mapping[str, Sequence[float]], dictionary_name: str = "DICT_4X4_100", fill: float = 0.7
) -> MarkerLayout:
    """A test layout: per object (Unity size), one centred marker on each face but the bottom, its side
    ``fill`` times the face's shorter side; ids 0, 1, ... in object order (+x, -x, +y, +z, -z)."""
    objects: dict[str, ObjectMarkers] = {}
    next_id = 0
    for name, size in sizes.items():
        sx, sy, sz = (float(v) for v in size)
        markers = []
        for face, (a, b) in (
            ("+x", (sy, sz)),
            ("-x", (sy, sz)),
            ("+y", (sx, sz)),
            ("+z", (sx, sy)),
            ("-z", (sx, sy)),
        ):
            markers.append(MarkerSpec(id=next_id, face=face, size=round(fill * min(a, b), 4)))
            next_id += 1
        objects[name] = ObjectMarkers(size=(sx, sy, sz), markers=tuple(markers))
    return MarkerLayout(dictionary=dictionary_name, objects=objects)


def _pose(t: npt.ArrayLike, what: str) -> FloatArray:
    arr = np.asarray(t, dtype=np.float64)
    if arr.shape != (4, 4) or not np.all(np.isfinite(arr)) or not np.allclose(arr[3], [0, 0, 0, 1]):
        raise ValueError(f"{what} must be a finite 4x4 rigid transform")
    r = arr[:3, :3]
    if not np.allclose(r @ r.T, np.eye(3), atol=1e-6) or np.linalg.det(r) < 0:
        raise ValueError(f"{what}'s rotation is not a proper rotation")
    return arr


def _occluder(o: Occluder | tuple[npt.ArrayLike, Sequence[float]]) -> Occluder:
    size = np.asarray(o[1], dtype=np.float64).reshape(-1)
    if size.shape != (3,) or not np.all(size > 0):
        raise ValueError(f"an occluder's size must be 3 positive extents, got {o[1]!r}")
    return Occluder(_pose(o[0], "occluder pose"), (float(size[0]), float(size[1]), float(size[2])))


def _quat_wxyz(r: FloatArray) -> list[float]:
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(r, dtype=np.float64).ravel())
    return [float(v) for v in q]


def _add_texture(spec: Any, name: str, image_bgr: npt.NDArray[np.uint8]) -> str:
    """A 2D RGB texture from an image whose row 0 is its top; returns the material's name."""
    rgb = np.ascontiguousarray(cv2.cvtColor(image_bgr, cv2.COLOR_BGR2RGB)[::-1])  # GL: v = 0 is row 0
    h, w = rgb.shape[:2]
    tex = spec.add_texture(name=name, type=mujoco.mjtTexture.mjTEXTURE_2D, width=w, height=h, nchannel=3)
    tex.colorspace = mujoco.mjtColorSpace.mjCOLORSPACE_LINEAR
    tex.data = rgb.tobytes()
    mat = spec.add_material(name=name, rgba=[1.0, 1.0, 1.0, 1.0], specular=0.0, shininess=0.0)
    mat.reflectance = 0.0
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = name
    return name


def _add_plate(
    spec: Any,
    body: Any,
    name: str,
    corners: FloatArray,
    uv: FloatArray,
    normal: FloatArray,
    material: str,
) -> None:
    """A thin textured plate: ``corners`` (4, 3) of its front face in the body frame, top-left, top-right,
    bottom-right, bottom-left as seen from outside (from ``+normal``), ``uv`` (4, 2) their texture
    coordinates (u right, v down the image, 0..1)."""
    ccw = [0, 3, 2, 1]  # seen from outside: MuJoCo's faces are counter-clockwise
    front = corners[ccw]
    back = corners[ccw] - normal * _PLATE_DEPTH_M
    centre = front.mean(axis=0)
    verts = np.vstack([front, back]) - centre
    tex = np.vstack([uv[ccw], uv[ccw]])
    tex[:, 1] = 1.0 - tex[:, 1]  # GL's v runs up from the texture's first row (flipped on upload)
    faces = [(0, 1, 2), (0, 2, 3), (4, 6, 5), (4, 7, 6)]
    for a in range(4):
        b = (a + 1) % 4
        faces += [(a, a + 4, b + 4), (a, b + 4, b)]
    mesh = spec.add_mesh(name=name)
    mesh.uservert = verts.ravel().tolist()
    mesh.usertexcoord = tex.ravel().tolist()
    mesh.userface = [int(i) for f in faces for i in f]
    mesh.inertia = mujoco.mjtMeshInertia.mjMESH_INERTIA_SHELL
    body.add_geom(
        name=name,
        type=mujoco.mjtGeom.mjGEOM_MESH,
        meshname=name,
        material=material,
        pos=centre.tolist(),
        contype=0,
        conaffinity=0,
        mass=0.0,
    )


def _marker_texture(layout: MarkerLayout, marker_id: int) -> tuple[npt.NDArray[np.uint8], int]:
    """The marker in a quiet zone of one cell, BGR, and its cells across (black border included)."""
    d = dictionary(layout.dictionary)
    cells = int(d.markerSize) + 2
    img = cv2.aruco.generateImageMarker(d, marker_id, cells * _CELL_PX)
    img = cv2.copyMakeBorder(img, _CELL_PX, _CELL_PX, _CELL_PX, _CELL_PX, cv2.BORDER_CONSTANT, value=255)
    bgr = np.asarray(cv2.cvtColor(img, cv2.COLOR_GRAY2BGR), dtype=np.uint8)
    return bgr, cells


def _marker_plate(
    obj: ObjectMarkers, marker: MarkerSpec, corners: FloatArray, cells: int
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The plate's corners (TL, TR, BR, BL) in the right-handed body frame, their uv and the outward
    normal: the marker's black square at ``corners``, a quiet zone of one cell around it clipped to the
    face."""
    tl, tr, _, bl = corners
    right = (tr - tl) / np.linalg.norm(tr - tl)
    up = (tl - bl) / np.linalg.norm(tl - bl)
    normal = np.cross(right, up)
    centre = corners.mean(axis=0)
    half = np.asarray(box_extents_rh(obj.size)) / 2
    face_centre = normal * float(np.abs(normal) @ half)
    # the face's half extents along right and up, and the marker centre relative to the face centre
    w2, h2 = float(np.abs(right) @ half), float(np.abs(up) @ half)
    mx, my = float((centre - face_centre) @ right), float((centre - face_centre) @ up)
    s = marker.size
    q = s / cells  # one cell of quiet zone
    full = s + 2 * q
    x0, x1 = max(mx - s / 2 - q, -w2), min(mx + s / 2 + q, w2)
    y0, y1 = max(my - s / 2 - q, -h2), min(my + s / 2 + q, h2)
    pts, uvs = [], []
    for x, y in ((x0, y1), (x1, y1), (x1, y0), (x0, y0)):  # TL, TR, BR, BL
        pts.append(face_centre + right * x + up * y)
        uvs.append(((x - (mx - full / 2)) / full, ((my + full / 2) - y) / full))
    return np.array(pts), np.array(uvs), normal


class MarkerScene:
    """A table, the layout's objects at poses ``T_base_Or`` (object id -> 4x4, robot base), optionally
    the ChArUco board at ``board_pose`` (T_base_board, OpenCV's board frame) and occluding boxes, seen by
    an ideal pinhole camera of ``image_size`` (w, h) and vertical field of view ``fovy_deg``."""

    def __init__(
        self,
        layout: MarkerLayout,
        objects: Mapping[str, npt.ArrayLike],
        board_pose: npt.ArrayLike | None = None,
        occluders: Iterable[Occluder | tuple[npt.ArrayLike, Sequence[float]]] = (),
        image_size: tuple[int, int] = (1280, 720),
        fovy_deg: float = 50.0,
    ) -> None:
        unknown = sorted(set(objects) - set(layout.objects))
        if unknown:
            raise PerceptionError(f"objects {unknown} are not in the marker layout")
        w, h = (int(v) for v in image_size)
        if w <= 0 or h <= 0 or not 1.0 < fovy_deg < 179.0:
            raise ValueError(f"bad image size {image_size} or field of view {fovy_deg}")
        self.layout = layout
        self.image_size = (w, h)
        self.fovy_deg = float(fovy_deg)
        self._poses = {k: _pose(v, f"pose of {k!r}") for k, v in objects.items()}
        self._board_pose = None if board_pose is None else _pose(board_pose, "board_pose")
        self._occluders = [_occluder(o) for o in occluders]
        self.model = self._build().compile()
        self.data = mujoco.MjData(self.model)
        self._mocap = {
            k: int(self.model.body_mocapid[mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, k)])
            for k in self._poses
        }
        self._cam = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_CAMERA, _CAMERA)
        for k, t in self._poses.items():
            self._set_mocap(k, t)
        self._offscreen: _Offscreen | None = _Offscreen(self.model, self._cam, w, h)

    # -- the model ---------------------------------------------------------------------------------

    def _build(self) -> Any:
        w, h = self.image_size
        spec = mujoco.MjSpec()
        spec.modelname = "marker_scene"
        spec.visual.global_.offwidth = w
        spec.visual.global_.offheight = h
        spec.visual.quality.offsamples = 4
        spec.stat.extent = 1.0
        spec.stat.center = [0.6, 0.0, 0.0]
        spec.visual.map.znear = 0.01  # x extent: 1 cm
        spec.visual.map.zfar = 20.0
        spec.visual.headlight.active = 1
        spec.visual.headlight.ambient = [0.55, 0.55, 0.55]
        spec.visual.headlight.diffuse = [0.45, 0.45, 0.45]
        spec.visual.headlight.specular = [0.0, 0.0, 0.0]
        world = spec.worldbody

        spec.add_texture(
            name="table",
            type=mujoco.mjtTexture.mjTEXTURE_2D,
            builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
            width=256,
            height=256,
            rgb1=[0.65, 0.58, 0.48],
            rgb2=[0.62, 0.555, 0.46],
            mark=mujoco.mjtMark.mjMARK_RANDOM,
            random=0.02,
            markrgb=[0.5, 0.44, 0.36],
        )
        mat = spec.add_material(name="table", texuniform=True, texrepeat=[8.0, 8.0], specular=0.0)
        mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "table"
        world.add_geom(
            name="table",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            pos=[0.6, 0.0, -0.02],
            size=[2.5, 2.5, 0.02],
            material="table",
        )
        world.add_camera(name=_CAMERA, pos=[0.0, 0.0, 1.0], fovy=self.fovy_deg)

        for k, (name, t) in enumerate(self._poses.items()):
            obj = self.layout.objects[name]
            body = world.add_body(name=name, mocap=True, pos=t[:3, 3].tolist(), quat=_quat_wxyz(t[:3, :3]))
            body.add_geom(
                name=f"{name}/box",
                type=mujoco.mjtGeom.mjGEOM_BOX,
                size=[e / 2 - BOX_INSET_M for e in box_extents_rh(obj.size)],
                rgba=list(_BOX_RGBAS[k % len(_BOX_RGBAS)]),
                contype=0,
                conaffinity=0,
            )
            corners = self.layout.corners_rh(name)
            for marker in obj.markers:
                image, cells = _marker_texture(self.layout, marker.id)
                mat_name = _add_texture(spec, f"marker/{marker.id}", image)
                pts, uv, normal = _marker_plate(obj, marker, corners[marker.id], cells)
                _add_plate(spec, body, f"marker/{marker.id}", pts, uv, normal, mat_name)

        if self._board_pose is not None:
            self._add_board(spec)

        for k, occ in enumerate(self._occluders):
            world.add_geom(
                name=f"occluder/{k}",
                type=mujoco.mjtGeom.mjGEOM_BOX,
                pos=occ.pose[:3, 3].tolist(),
                quat=_quat_wxyz(occ.pose[:3, :3]),
                size=[float(e) / 2 for e in occ.size],
                rgba=[0.35, 0.35, 0.38, 1.0],
            )
        return spec

    def _add_board(self, spec: Any) -> None:
        assert self._board_pose is not None
        b = self.layout.board
        width, height = b.squares[0] * b.square, b.squares[1] * b.square
        margin = round(_BOARD_MARGIN_M * _BOARD_PX_PER_M)
        size = (round(width * _BOARD_PX_PER_M) + 2 * margin, round(height * _BOARD_PX_PER_M) + 2 * margin)
        grey = charuco_board(b, self.layout.dictionary).generateImage(size, marginSize=margin, borderBits=1)
        mat_name = _add_texture(spec, "board", cv2.cvtColor(grey, cv2.COLOR_GRAY2BGR))
        m = _BOARD_MARGIN_M
        # board frame: x along the first row, y down the page, z into the board; the front faces -z
        local = np.array(
            [[-m, -m, 0.0], [width + m, -m, 0.0], [width + m, height + m, 0.0], [-m, height + m, 0.0]]
        )
        uv = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
        t = self._board_pose
        body = spec.worldbody.add_body(name="board", pos=t[:3, 3].tolist(), quat=_quat_wxyz(t[:3, :3]))
        _add_plate(spec, body, "board", local, uv, np.array([0.0, 0.0, -1.0]), mat_name)

    # -- state -------------------------------------------------------------------------------------

    def _set_mocap(self, object_id: str, t: FloatArray) -> None:
        i = self._mocap[object_id]
        self.data.mocap_pos[i] = t[:3, 3]
        self.data.mocap_quat[i] = _quat_wxyz(t[:3, :3])

    def pose(self, object_id: str) -> FloatArray:
        """T_base_Or of an object now."""
        return self._poses[object_id].copy()

    @property
    def object_ids(self) -> tuple[str, ...]:
        return tuple(self._poses)

    def move(self, object_id: str, pose: npt.ArrayLike) -> None:
        """Put an object at another pose T_base_Or (for the next render)."""
        if object_id not in self._poses:
            raise KeyError(f"no object {object_id!r} in the scene; have {sorted(self._poses)}")
        t = _pose(pose, f"pose of {object_id!r}")
        self._poses[object_id] = t
        self._set_mocap(object_id, t)

    # -- the camera --------------------------------------------------------------------------------

    def intrinsics(self) -> Intrinsics:
        """The rendered camera's K (no distortion), in OpenCV's pixel convention (see the module doc)."""
        return pinhole_intrinsics(self.image_size, self.fovy_deg)

    def render(self, t_base_cam: npt.ArrayLike) -> npt.NDArray[np.uint8]:
        """A BGR image (h, w, 3) from a camera at T_base_cam (OpenCV's axes)."""
        t = _pose(t_base_cam, "T_base_cam")
        if self._offscreen is None:
            raise PerceptionError("this MarkerScene is closed")
        self.model.cam_pos[self._cam] = t[:3, 3]
        self.model.cam_quat[self._cam] = _quat_wxyz(t[:3, :3] @ _OPENCV_TO_MUJOCO_CAM)
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_camlight(self.model, self.data)
        rgb = self._offscreen.render(self.model, self.data)
        return np.ascontiguousarray(cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))

    def close(self) -> None:
        """Release the GL context."""
        if self._offscreen is not None:
            self._offscreen.close()
            self._offscreen = None

    def __enter__(self) -> MarkerScene:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _new_context(cls: Any, width: int, height: int) -> Any:
    """``cls(width, height)``; one that fails half-way is let go quietly (its ``__del__`` would complain
    that it has nothing to free, as an unraisable exception) and the failure raised as a _NoContext."""
    hook = sys.unraisablehook
    sys.unraisablehook = lambda _: None
    try:
        try:
            return cls(width, height)
        except Exception as exc:
            reason = f"{type(exc).__name__}: {exc}"
        gc.collect()  # the half-made context goes now, while its complaint is ignored
    finally:
        sys.unraisablehook = hook
    raise _NoContext(reason)


class _NoContext(RuntimeError):
    pass


class _Offscreen:
    """MuJoCo's offscreen rendering on a GL context of our own: the backend is ``MUJOCO_GL`` (egl when
    unset), whatever ``mujoco.gl_context`` chose when mujoco was first imported."""

    def __init__(self, model: Any, camera: int, width: int, height: int) -> None:
        backend = (os.environ.get("MUJOCO_GL") or "egl").lower().strip()
        self._gl: Any = None
        self._ctx: Any = None
        try:
            if backend == "egl":
                from mujoco.egl import GLContext
            elif backend == "osmesa":
                from mujoco.osmesa import GLContext
            elif backend == "glfw":
                from mujoco.glfw import GLContext
            else:
                raise ImportError(f"MUJOCO_GL={backend!r} is not one of egl, osmesa, glfw")
            self._gl = _new_context(GLContext, width, height)
            self._gl.make_current()
            self._ctx = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_100)
        except Exception as exc:  # no usable GL backend here
            self.close()
            why = str(exc) if isinstance(exc, _NoContext) else f"{type(exc).__name__}: {exc}"
            raise PerceptionError(
                f"no OpenGL backend for MuJoCo rendering (MUJOCO_GL={backend}): {why.rstrip('.')}. "
                "Headless, use MUJOCO_GL=egl (Mesa's llvmpipe works) or osmesa"
            ) from exc
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._ctx)
        self._scene = mujoco.MjvScene(model, maxgeom=model.ngeom + 16)
        self._scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
        self._scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
        self._scene.flags[mujoco.mjtRndFlag.mjRND_SKYBOX] = 0
        self._option = mujoco.MjvOption()
        self._camera = mujoco.MjvCamera()
        self._camera.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._camera.fixedcamid = camera
        self._rect = mujoco.MjrRect(0, 0, width, height)
        self._rgb = np.empty((height, width, 3), dtype=np.uint8)

    def render(self, model: Any, data: Any) -> npt.NDArray[np.uint8]:
        """RGB, row 0 at the top."""
        self._gl.make_current()
        mujoco.mjv_updateScene(
            model, data, self._option, None, self._camera, mujoco.mjtCatBit.mjCAT_ALL, self._scene
        )
        mujoco.mjr_render(self._rect, self._scene, self._ctx)
        mujoco.mjr_readPixels(self._rgb, None, self._rect, self._ctx)
        return self._rgb[::-1]

    def close(self) -> None:
        if self._ctx is not None:
            self._gl.make_current()
            self._ctx.free()
            self._ctx = None
        if self._gl is not None:
            self._gl.free()
            self._gl = None
