"""Build ``src/thermobearing/datasets/registry.json`` from a data folder with per-dataset manifests.

    python dev/build_data_registry.py ../shared/data

Every file's SHA-256 is computed here (not copied) and must match its manifest's; the download URL
is the byte-identical public copy the manifest names (repository, commit, path), served by
raw.githubusercontent.com. The manifests' metadata (labels, rates, speeds, sources, licences) are
kept as they are, so that a fetched folder carries the same ``<dataset>/manifest.json``.
"""
from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path
from urllib.parse import quote

DATASETS = ("cwru", "cwru_fan_end", "mfpt", "ims")
#: The manifests' per-file keys under the package's one spelling of the shaft speed (speed_rpm).
RENAMED_FILE_KEYS = {"rpm": "speed_rpm", "rpm_source": "speed_rpm_source",
                     "rpm_nominal_for_load": "speed_rpm_nominal_for_load"}


def renamed(record: dict) -> dict:
    """``record`` with its keys in :data:`RENAMED_FILE_KEYS` renamed, in the same order."""
    return {RENAMED_FILE_KEYS.get(k, k): v for k, v in record.items()}
OUT = Path(__file__).resolve().parents[1] / "src" / "thermobearing" / "datasets" / "registry.json"


def sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def main(root: str) -> int:
    root = Path(root)
    out = {"format": 1, "note": "built by dev/build_data_registry.py; SHA-256 computed from the files",
           "datasets": {}}
    for name in DATASETS:
        manifest = json.loads((root / name / "manifest.json").read_text())
        for f in manifest["files"]:
            digest = sha256(root / name / f["file"])
            if digest != f["sha256"]:
                raise SystemExit(f"{name}/{f['file']}: SHA-256 {digest} differs from the manifest's {f['sha256']}")
            if (root / name / f["file"]).stat().st_size != f["size_bytes"]:
                raise SystemExit(f"{name}/{f['file']}: size differs from the manifest's")
            f["url"] = (f"https://raw.githubusercontent.com/{f['source_repo']}/{f['source_commit']}/"
                        f"{quote(f['source_path'])}")
        manifest["files"] = [renamed(f) for f in manifest["files"]]
        out["datasets"][name] = manifest
    OUT.write_text(json.dumps(out, indent=1, ensure_ascii=False) + "\n")
    n = sum(len(d["files"]) for d in out["datasets"].values())
    print(f"wrote {OUT}: {n} files in {len(DATASETS)} datasets, SHA-256 checked")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "../shared/data"))
