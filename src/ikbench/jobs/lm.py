"""Rule lm: the LM baseline (Table 7) on every pose of a study -> {root}/lm.parquet.

python -m ikbench.jobs.lm --spec JSON --poses {root}/poses.yaml --out {root}/lm.parquet
"""

from __future__ import annotations

from ikbench.jobs.entry import parser, run_main
from ikbench.runs.atomic import write_frame
from ikbench.runs.lm_baseline import lm_baseline
from ikbench.runs.pose_sets import read_pose_set

__all__ = ["main"]


def main(argv=None) -> int:
    parse = parser("lm", __doc__)
    parse.add_argument("--poses", required=True)
    parse.add_argument("--out", required=True)

    def work(args) -> None:
        poses = read_pose_set(args.poses, args.spec["poses"])
        write_frame(lm_baseline(args.spec, poses), args.out)

    return run_main("lm", parse, work, argv)


if __name__ == "__main__":
    raise SystemExit(main())
