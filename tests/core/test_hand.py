"""The OpenXR joint order, the 21-joint subset and its graph."""

from __future__ import annotations

import itertools

from ahead.core import hand

FINGERS = ("index", "middle", "ring", "little")


def test_openxr_order_matches_the_extension() -> None:
    assert len(hand.OPENXR_JOINTS) == hand.NUM_OPENXR_JOINTS == 26
    assert hand.OPENXR_JOINTS[:6] == (
        "palm",
        "wrist",
        "thumb_metacarpal",
        "thumb_proximal",
        "thumb_distal",
        "thumb_tip",
    )
    for f, finger in enumerate(FINGERS):
        base = 6 + 5 * f
        parts = ("metacarpal", "proximal", "intermediate", "distal", "tip")
        assert hand.OPENXR_JOINTS[base : base + 5] == tuple(f"{finger}_{p}" for p in parts)
    assert hand.PALM == 0
    assert hand.WRIST == 1


def test_subset_has_21_joints_and_drops_exactly_the_metacarpals() -> None:
    assert len(hand.JOINTS21) == hand.NUM_JOINTS == 21
    dropped = set(range(26)) - set(hand.JOINTS21)
    assert dropped == {2, 6, 11, 16, 21}
    assert hand.METACARPALS == (2, 6, 11, 16, 21)
    assert all(hand.OPENXR_JOINTS[i].endswith("_metacarpal") for i in dropped)
    assert list(hand.JOINTS21) == sorted(hand.JOINTS21)  # OpenXR order of the survivors
    assert tuple(hand.OPENXR_JOINTS[i] for i in hand.JOINTS21) == hand.JOINTS21_NAMES
    assert hand.JOINTS21_NAMES[hand.PALM21] == "palm"
    assert hand.JOINTS21_NAMES[hand.WRIST21] == "wrist"
    # Paper III-A.1: wrist, palm, three thumb joints, four joints for each other finger.
    names = hand.JOINTS21_NAMES
    assert sum(n.startswith("thumb_") for n in names) == 3
    for finger in FINGERS:
        assert sum(n.startswith(f"{finger}_") for n in names) == 4


def test_edges21_is_a_spanning_tree() -> None:
    edges = hand.EDGES21
    assert len(edges) == 20
    assert len(set(edges)) == 20
    # Union-find: 20 edges over 21 nodes with no cycle is a spanning tree.
    parent = list(range(21))

    def find(x: int) -> int:
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for a, b in edges:
        assert 0 <= a < 21 and 0 <= b < 21 and a != b
        ra, rb = find(a), find(b)
        assert ra != rb, f"edge {a}-{b} closes a cycle"
        parent[ra] = rb
    assert len({find(i) for i in range(21)}) == 1


def test_edges21_join_anatomically_adjacent_joints() -> None:
    expected = {("wrist", "palm"), ("wrist", "thumb_proximal")}
    expected |= {("thumb_proximal", "thumb_distal"), ("thumb_distal", "thumb_tip")}
    for f in FINGERS:
        chain = [f"{f}_proximal", f"{f}_intermediate", f"{f}_distal", f"{f}_tip"]
        expected.add(("wrist", chain[0]))  # the dropped metacarpal is contracted into the wrist
        expected |= set(itertools.pairwise(chain))
    names = hand.JOINTS21_NAMES
    got = {(names[a], names[b]) for a, b in hand.EDGES21}
    assert got == expected


def test_edges21_point_from_parent_to_child() -> None:
    """(parent, child): the wrist is the root, so it is never a child, and every other joint is one once."""
    children = [c for _, c in hand.EDGES21]
    assert sorted(children) == sorted(set(range(21)) - {hand.WRIST21})
