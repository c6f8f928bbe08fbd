"""``thermobearing config``: print a complete, commented run configuration."""
from __future__ import annotations

from thermobearing.model.config import to_toml
from thermobearing.model.params import PRESETS, preset


EXAMPLES = """examples:
  thermobearing config > run.toml                 # edit, then: thermobearing simulate --config run.toml
  thermobearing config --preset paper2021 | grep temperature_K
"""


def register(sub):
    ap = sub.add_parser("config", help="print a complete, commented TOML configuration",
                        description="Print every parameter of a preset as commented TOML: "
                                    "`thermobearing config --preset paper2021 > run.toml`.")
    ap.add_argument("--preset", default="paper2021", choices=PRESETS, help="parameter preset (default paper2021)")
    ap.set_defaults(func=run)


def run(args) -> int:
    print(to_toml(preset(args.preset), comments=True, preset_name=args.preset), end="")
    return 0
