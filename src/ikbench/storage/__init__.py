"""Files that cannot rot silently: atomic writes with Parquet page checksums and a SHA-256
digest beside each file (:mod:`~ikbench.storage.atomic`, :mod:`~ikbench.storage.digests`), the
one checked reader (:mod:`~ikbench.storage.parquet_read`), the run-table schemas
(:mod:`~ikbench.storage.records`), the checks and set-aside of damaged files
(:mod:`~ikbench.storage.integrity`) and ``ikbench verify`` (:mod:`~ikbench.storage.verify`)."""
