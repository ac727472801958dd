#!/usr/bin/env bash
# Prints the Python interpreter that sees the Debian packages setup.sh installs (numpy, pybind11,
# pytest, dask): RECTATLAS_PYTHON when set, else python3 on PATH when it has them, else the
# system's python3 (a python3 earlier on PATH, such as a pyenv one, may not see them).
# Exits 1 when none does.
for py in ${RECTATLAS_PYTHON:-} python3 /usr/bin/python3; do
  if command -v "$py" >/dev/null 2>&1 && "$py" -c "import numpy, pybind11" 2>/dev/null; then
    command -v "$py"
    exit 0
  fi
done
exit 1
