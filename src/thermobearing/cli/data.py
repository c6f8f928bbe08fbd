"""``thermobearing data``: list, fetch and locate the public CWRU, MFPT and IMS recordings."""
from __future__ import annotations

import json
import sys

EXAMPLES = """examples:
  thermobearing data list
  thermobearing data fetch cwru/130.mat          # one record (2.9 MB) into the user cache
  thermobearing data fetch                       # all 38 records (about 100 MB)
  thermobearing data fetch --from ~/bearing-data # copy, verified, from a folder that holds them
  thermobearing data verify                      # recompute every local record's SHA-256
  thermobearing diagnose "$(thermobearing data path cwru/130.mat)"
"""


def register(sub) -> None:
    from thermobearing.cli import HelpFormatter
    from thermobearing.datasets import ENV_CACHE, ENV_DATA, ENV_URL

    ap = sub.add_parser(
        "data", help="list, fetch (SHA-256 verified) and locate the public CWRU, MFPT and IMS recordings",
        description="The public bearing recordings the tests and examples use: CWRU drive end (cwru) and fan "
                    "end (cwru_fan_end), MFPT (mfpt), IMS (ims). Records are downloaded into the user cache "
                    f"(${ENV_CACHE} to choose it), or copied from a local folder (--from); ${ENV_DATA}=DIR uses "
                    f"such a folder in place; ${ENV_URL} names a mirror.",
)
    ds = ap.add_subparsers(dest="data_command", metavar="ACTION")
    ls = ds.add_parser("list", help="the registered records, their labels and whether they are here",
                       description="The registered records, their labels and whether they are here.")
    ls.add_argument("names", nargs="*", metavar="NAME", help="datasets or records (default: all)")
    ls.add_argument("--json", action="store_true", help="print one JSON object")
    ft = ds.add_parser("fetch", help="download (or copy with --from) records into the cache, verified",
                       description="Download records into the cache, or copy them from a local folder, each "
                                   "verified by its SHA-256. Records already there are kept.",
                       epilog="example:\n  thermobearing data fetch cwru mfpt\n", formatter_class=HelpFormatter)
    ft.add_argument("names", nargs="*", metavar="NAME",
                    help="datasets (cwru, cwru_fan_end, mfpt, ims) or records (cwru/130.mat); default: all")
    ft.add_argument("--from", dest="source", metavar="DIR", help="copy from this folder (<dataset>/<file>) "
                                                                  "instead of downloading")
    ft.add_argument("--url", metavar="URL", help=f"download from this mirror (<dataset>/<file>) instead of each "
                                                 f"record's public URL (default: ${ENV_URL}, else none)")
    ft.add_argument("--cache", metavar="DIR", help=f"target folder (default: ${ENV_CACHE}, else the user cache)")
    vf = ds.add_parser("verify", help="recompute the SHA-256 of the local records",
                       description="Recompute the SHA-256 of the local records (THERMOBEARING_DATA, then the cache); "
                                   "exit code 1 if one is missing or differs from the registry.")
    vf.add_argument("names", nargs="*", metavar="NAME", help="datasets or records (default: all)")
    pt = ds.add_parser("path", help="print the local file of a record (or the data folder)",
                       description="Print the local file of a record, or the data folder without NAME; "
                                   "exit code 2 if the record is not here.")
    pt.add_argument("name", nargs="?", metavar="NAME", help="a record, e.g. cwru/130.mat")
    ap.set_defaults(func=run, _parser=ap)


def run(args) -> int:
    from thermobearing import datasets as D

    if args.data_command is None:
        args._parser.print_help()
        print("error: an action is required: list, fetch, verify or path", file=sys.stderr)
        return 2
    if args.data_command == "path":
        if args.name is None:
            print(D.data_dir())
        else:
            print(D.path(args.name, download=False))
        return 0
    if args.data_command == "fetch":
        files = D.fetch(args.names, source=args.source, url=args.url, cache=args.cache,
                        progress=sys.stderr.isatty(), log=print)
        print(f"{len(files)} records in {files[0].parents[1] if files else D.cache_dir()}")
        return 0
    if args.data_command == "verify":
        result = D.verify(args.names)
        for name, state in result.items():
            print(f"{name:42} {state}")
        bad = sum(state != "ok" for state in result.values())
        print(f"{len(result) - bad} of {len(result)} records verified in {D.data_dir()}"
              + (f"; {bad} missing or different: {D.FETCH_HINT}" if bad else ""))
        return 1 if bad else 0
    rows = D.status(args.names)
    if args.json:
        print(json.dumps({"data_dir": str(D.data_dir()), "records": rows}))
        return 0
    reg = D.registry()
    for dataset in dict.fromkeys(r["dataset"] for r in rows):
        m = reg[dataset]
        print(f"{dataset}: {m['dataset']}")
        print(f"  source: {m['official_source']}; licence: {m.get('licence', 'see the source')}")
        for r in (r for r in rows if r["dataset"] == dataset):
            where = r["path"] or "missing"
            print(f"  {r['name']:42} {str(r['fault_location']):8} {r['size_bytes'] / 1e6:5.1f} MB  {where}")
    here = sum(r["path"] is not None for r in rows)
    print(f"{here} of {len(rows)} records here; data folder {D.data_dir()}")
    if here < len(rows):
        print(f"missing records: {D.FETCH_HINT}")
    return 0
