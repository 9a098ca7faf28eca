#!/usr/bin/env python3
"""A failing distributed run against the same serial run (tests/distributed).

usage: compare_failure.py CEMDEM CASE.prm RANKS [--older-checkpoint] [--set KEY=VALUE ...]

Runs CASE serially with the particles in id order ('sort interval' 0, the
order every rank keeps) and under `mpirun -np RANKS`, each with the --set
options, which must make it fail (unstable, or an error rank 0 meets while
the others wait for it). Passes when both exit with status 1
and the distributed run, like the serial one, prints one error, from rank 0
(no rank's own, no abort of one rank before rank 0 has written), with the
serial run's words (the same step, particle and cause), and writes what the
serial run writes: summary.json "failed" at the same step and the same last
good state, last_good_state.csv to the byte. With --older-checkpoint the
error's last good checkpoint may be an earlier one than the serial run's:
a serial run keeps the whole state of every history row in memory and
writes it when it fails, a distributed one only the grains (the checkpoint
it names is the last it wrote).
"""
import json, os, re, shutil, subprocess, sys, tempfile

CHECKPOINT = re.compile(r", the last good checkpoint is DIR/checkpoint.h5 \(step (\d+)\)")


def errors(output, directory):
    return [l.replace(directory, "DIR") for l in output.splitlines() if "cemdem: error" in l]


def checkpoint_steps(lines):
    """The lines without their checkpoint clause, and the clause's steps."""
    steps = [int(m.group(1)) for l in lines for m in CHECKPOINT.finditer(l)]
    return [CHECKPOINT.sub("", l) for l in lines], steps


def main():
    cemdem, case, ranks = sys.argv[1], sys.argv[2], int(sys.argv[3])
    run = [cemdem, "run", case, "--quiet", "--threads", "1",
           "--set", "Neighbor search/sort interval=0"]
    for k, a in enumerate(sys.argv):
        if a == "--set":
            run += ["--set", sys.argv[k + 1]]
    tmp = tempfile.mkdtemp(prefix="cemdem_mpi_failure_")
    try:
        serial, dist = os.path.join(tmp, "serial"), os.path.join(tmp, "dist")
        s = subprocess.run(run + ["-o", serial], stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True)
        cmd = ["mpirun", "--oversubscribe", "--allow-run-as-root", "-np", str(ranks)]
        env = dict(os.environ, OMP_NUM_THREADS="1")
        d = subprocess.run(cmd + run + ["-o", dist], env=env, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True)
        failures = []
        if s.returncode != 1 or d.returncode != 1:
            failures.append("exit status: serial %d, distributed %d (both must be 1)" %
                            (s.returncode, d.returncode))
        es, ed = errors(s.stdout, serial), errors(d.stdout, dist)
        if "--older-checkpoint" in sys.argv:
            (es, cs), (ed, cd) = checkpoint_steps(es), checkpoint_steps(ed)
            if len(cs) != 1 or len(cd) != 1 or cd[0] > cs[0]:
                failures.append("last good checkpoints: serial at %s, distributed at %s" % (cs, cd))
        if len(es) != 1 or es != ed:
            failures.append("errors:\n  serial %s\n  distributed %s" % (es, ed))
        if "MPI_ABORT was invoked on rank" in d.stdout and \
                "MPI_ABORT was invoked on rank 0 " not in d.stdout:
            failures.append("a rank other than 0 ended the run")
        sa = json.load(open(os.path.join(serial, "summary.json")))
        sb = json.load(open(os.path.join(dist, "summary.json")))
        for key in ("status", "failed_at_step"):
            if sa.get(key) != sb.get(key):
                failures.append("summary.json %s: serial %s, distributed %s" %
                                (key, sa.get(key), sb.get(key)))
        la = open(os.path.join(serial, "last_good_state.csv"), "rb").read()
        lb = open(os.path.join(dist, "last_good_state.csv"), "rb").read()
        if la != lb:
            failures.append("last_good_state.csv differs (%d and %d bytes)" % (len(la), len(lb)))
        if failures:
            sys.exit("\n".join(failures) + "\n--- distributed output:\n" + d.stdout)
        print("the same failure: %s" % es[0])
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


main()
