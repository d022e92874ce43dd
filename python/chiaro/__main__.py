"""`python -m chiaro ...`: the `chiaro` command line (the same code as the
binary's: render, info, bench, sweep, turntable, diff, view), which here also
reads STEP and IGES parts (.step, .stp, .iges, .igs) through `load_step`,
as models and as scene objects' files."""

import sys

from . import _chiaro
from ._arrays import Mesh


def _read_part(path):
    """A part as the engine's checked mesh: its B-rep normals and face ids."""
    from .step import load_step

    part = load_step(path)
    return Mesh(part.vertices, part.faces, part.normals, face_ids=part.face_ids)._handle


def main(argv=None) -> int:
    """Runs the command line `argv` (default: this process's arguments) and returns its exit status."""
    args = sys.argv[1:] if argv is None else list(argv)
    return _chiaro.run_command_line(["chiaro", *args], _read_part)


if __name__ == "__main__":
    sys.exit(main())
