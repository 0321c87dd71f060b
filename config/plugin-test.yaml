# config/plugin-test.yaml: config/test.yaml plus the example solver plugin DE (the package
# examples/ikbench-de, installed by `make setup`; docs/solvers.md). Given after test.yaml, it
# changes only the keys below (Snakemake merges the --configfile files in order: mappings key
# by key, a list replaced whole):
#   snakemake -c2 --configfile config/test.yaml config/plugin-test.yaml          # paper DAG
#   snakemake -c2 league --configfile config/test.yaml config/plugin-test.yaml   # the league
# DE runs in the Monte Carlo, the tuning, the trajectory task and the discrepancy stage's
# variants beside the built-in solvers, DE+LM in the tiny study, both in the league.
solvers:
  DE:
    tuning: {F: [0.3, 0.9], CR: [0.5, 1.0]}
protocol:
  solvers: [PSO, GWO, GA, JADE, ALO, DE]
tuning:
  solvers: [PSO, GWO, GA, JADE, ALO, DE]
trajectory:
  solvers: [PSO, GWO, GA, JADE, ALO, DE, LM]
studies:
  tiny:
    solvers: [GWO, JADE+LM, DE+LM]
league:
  solvers:
    DE: {queries: 4}
    DE+LM: {queries: 4}
