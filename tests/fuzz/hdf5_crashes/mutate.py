# Mutation replay: N mutants of a seed HDF5 file (8 random bytes overwritten
# anywhere in the file), each fed to a replay program; counts outcomes.
import os, random, resource, signal, subprocess, sys
prog, seed, n, tag = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
data = open(seed, 'rb').read()
rng = random.Random(27)
out = {'ok': 0, 'crash': 0, 'hang': 0, 'abnormal': 0}
kept = []
d = f'/work/scratch-reliab/d/mut-{tag}'
os.makedirs(d, exist_ok=True)
for i in range(n):
    b = bytearray(data)
    for _ in range(8):
        b[rng.randrange(len(b))] = rng.randrange(256)
    f = f'{d}/m{i}.h5'
    open(f, 'wb').write(b)
    # A hang is 20 s of CPU (SIGXCPU), not of wall clock: on a loaded
    # machine a replay at low priority can wait that long for a core.
    limit = lambda: resource.setrlimit(resource.RLIMIT_CPU, (20, 20))
    try:
        r = subprocess.run([prog, f], capture_output=True, timeout=3600,
                           preexec_fn=limit)
        if r.returncode == 0:
            out['ok'] += 1; os.remove(f); continue
        if r.returncode == -signal.SIGXCPU:
            k = 'hang'
        else:
            k = 'crash' if r.returncode < 0 or r.returncode >= 128 else 'abnormal'
    except subprocess.TimeoutExpired:
        k = 'hang'
    out[k] += 1
    kept.append((k, f))
print(tag, out, kept[:5], flush=True)
