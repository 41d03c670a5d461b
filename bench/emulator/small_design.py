# The runs of make_small_store.sh: "kind seed mu mu_rol damping" per line.
import random
rng = random.Random(2026)
n = 30
columns = []
for lo, hi in [(0.1, 0.9), (0.0, 0.5), (0.0, 0.8)]:
    cells = [(k + rng.random()) / n for k in range(n)]  # Latin hypercube: one point per stratum
    rng.shuffle(cells)
    columns.append([lo + c * (hi - lo) for c in cells])
design = list(zip(*columns))
seed = 100
for p in design:
    seed += 1
    print("design", seed, *("%.4f" % v for v in p))
for p in design[:3]:  # two more seeds at three design points: the seed-to-seed SD
    for _ in range(2):
        seed += 1
        print("repeat", seed, *("%.4f" % v for v in p))
for p in [(0.3, 0.1, 0.3), (0.6, 0.25, 0.5), (0.8, 0.4, 0.2)]:  # inside the design, fresh seeds
    seed += 1
    print("truth", seed, *("%.4f" % v for v in p))
