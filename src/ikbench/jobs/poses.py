"""Rule poses: a study's pose set (configured poses with their analytic-IK certificate, or a
generated workspace set).

    python -m ikbench.jobs.poses --spec JSON --out {root}/poses.yaml
"""

from __future__ import annotations

import logging

from ikbench.jobs.entry import parser, run_main
from ikbench.runs.pose_sets import build_pose_set, write_pose_set

__all__ = ["main"]

log = logging.getLogger("ikbench.jobs.poses")


def _work(args) -> None:
    records = build_pose_set(args.spec)
    write_pose_set(records, args.out, study=args.spec.get("study", ""))
    ill = sum(r.ill_conditioned for r in records)
    log.info("%d poses (%d ill-conditioned) -> %s", len(records), ill, args.out)


def main(argv=None) -> int:
    parse = parser("poses", __doc__)
    parse.add_argument("--out", required=True)
    return run_main("poses", parse, _work, argv)


if __name__ == "__main__":
    raise SystemExit(main())
