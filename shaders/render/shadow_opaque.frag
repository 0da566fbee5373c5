#version 460
// Shadow pass fragment stage for opaque casters: nothing to do. A separate shader without `discard` keeps
// early depth testing on (lavapipe then skips hidden fragments instead of running a shader per fragment).
void main() {}
