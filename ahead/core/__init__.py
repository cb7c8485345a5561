"""The I/O-free core: geometry, the hand model, the resampler and the head-centric transform.

Nothing in this package touches a socket, a file or an event loop; every piece is a plain class or
function that the tests drive directly.
"""
