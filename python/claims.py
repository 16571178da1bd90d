#!/usr/bin/python3
"""claims.py RESULTS_DIR: evaluates the paper's claims from the study's numbers, prints one line
per claim with its evidence and writes RESULTS_DIR/claims.json. Exit status 0 whatever the
verdicts (1 with --strict if any claim is not reproduced); 2 on missing or malformed data."""

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from granmod_study import cli  # noqa: E402


def main(argv=None):
    p = cli.parser(__doc__.splitlines()[0])
    p.add_argument("--json", type=Path, help="output file (default RESULTS_DIR/claims.json)")
    p.add_argument("--strict", action="store_true",
                   help="exit 1 when any claim is not reproduced")
    p.add_argument("-q", "--quiet", action="store_true", help="no evidence lines")
    args = p.parse_args(argv)
    from granmod_study import claims as claims_mod
    from granmod_study.results import Results

    results = Results(args.results_dir)
    evaluated = claims_mod.evaluate(results)
    out = args.json or results.directory / "claims.json"
    cli.write_atomically(out, json.dumps(evaluated, indent=1, ensure_ascii=False) + "\n")
    for c in evaluated:
        print(f"[{c['status']}] {c['id']}: {c['text']}")
        if not args.quiet:
            for e in c["evidence"]:
                print(f"    {e}")
    failed = any(c["status"] == claims_mod.NOT_REPRODUCED for c in evaluated)
    return 1 if args.strict and failed else 0


if __name__ == "__main__":
    sys.exit(cli.run(main))
