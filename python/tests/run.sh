#!/bin/sh
# The Python tests on a fresh machine: a virtualenv in .venv (git-ignored;
# CHIARO_VENV chooses another), maturin, numpy, pytest and the optional test
# dependencies (trimesh, dask[distributed], OpenCASCADE's wheel, mypy, and
# nbclient, nbformat and ipykernel for the notebooks, anywidget for the
# notebook viewer: tests that
# need one skip when it cannot be installed), the package built in release
# mode, then pytest. Exits non-zero on any failure. Arguments go to pytest.
set -eu
repo=$(cd "$(dirname "$0")/../.." && pwd)
venv=${CHIARO_VENV:-$repo/.venv}
python=${PYTHON:-python3}

if [ ! -x "$venv/bin/python" ]; then
    "$python" -m venv "$venv"
fi
"$venv/bin/python" -m pip install --quiet --upgrade pip
"$venv/bin/python" -m pip install --quiet "maturin>=1.5,<2" numpy pytest
for optional in trimesh "dask[distributed]" cadquery-ocp-novtk mypy nbclient nbformat ipykernel anywidget; do
    "$venv/bin/python" -m pip install --quiet "$optional" ||
        echo "run.sh: could not install $optional; the tests that need it will skip" >&2
done
# The chiaro command too: some tests compare with its output.
(cd "$repo" && cargo build --release --quiet --workspace --bins)
(cd "$repo" && VIRTUAL_ENV="$venv" "$venv/bin/maturin" develop --release --quiet)
cd "$repo"
exec "$venv/bin/python" -m pytest -q python/tests "$@"
