#!/usr/bin/env bash
# Build the HTML documentation; warnings are errors.
#
#   bash docs/build.sh            # from the repository root (or from anywhere)
#
# Needs the docs extra: pip install -e ".[docs]". Step 1 writes docs/_generated/ (CLI reference
# from the argparse parser, config-key reference from params.SECTIONS, deviation tables from real
# simulations, cached by a hash of src/); step 2 is Sphinx. Output: docs/_build/html/index.html.
set -euo pipefail
cd "$(dirname "$0")/.."
python docs/generate.py
python -m sphinx -E -W --keep-going -b html docs docs/_build/html
