#!/usr/bin/env python3
"""One distributed run against the serial run of the same case (tests/distributed).

usage: compare_runs.py CEMDEM CASE.prm RANKS [--restart-from RANKS_A --stop STEP]
                      [--restart-from RANKS_A --signal-after TEXT] [--expect TEXT]
                      [--from-sorted-serial STEP] [--set KEY=VALUE ...]

Runs CASE serially (no mpirun) and under `mpirun -np RANKS`; with
--restart-from, the distributed run is one of RANKS_A ranks stopped with a
checkpoint after STEP steps and continued on RANKS ranks; with
--signal-after, the RANKS_A-rank run is stopped instead by SIGUSR1 sent to
mpirun as soon as it prints TEXT, and must exit with status 4 (interrupted,
checkpoint written, summary.json "interrupted"); a checkpoint of
--stop-after-steps must be at STEP itself. Passes when the
final states (final_state.csv: positions, velocities and spins at 17 digits),
the bond events and the shear-wave probes' results (vs.csv, swave/*.csv)
are the same bytes, and history.csv is the same but for
the energy tallies, which the ranks sum in their own order: those agree to
1e-9 of the largest term of the energy balance. The ParaView series of
the grains are in pieces, one per rank (and the broken bonds'), which
together hold every serial .vtu's records, bit for bit (grains by id, bonds
as a multiset of their lines). Without a restart, every dataset of
snapshots.h5 is the same bits, and summary.json is the same too (the
tallies as in history.csv) but for what
measures the run rather than the specimen: wall times, rates, the
checkpoint's file and the lateral boundary's own list rebuilds (a rank
rebuilds its list when grains migrate); the checkpoints of an interval are
written as often and the last at the same step. The distributed run's
summary.json accounts for its traffic ("distributed"): every particle owned
by one rank, whole ghost records (x, v, w: 72 B) and pair outputs (72 B)
sent, no ghosts on one rank, the same steps on every rank, and every step
of the run among them (a triaxial specimen's generation is decomposed too). With --expect, the
distributed run's output must also contain TEXT (a note it prints). With
--from-sorted-serial, the serial run re-sorts its particles along the grid
(`Neighbor search/sort interval = 5`) and stops with a checkpoint after
STEP steps; that checkpoint continued under mpirun on one rank is the
reference the continuation on RANKS ranks must equal (the serial run
continued serially goes on sorting, so its sums run in another order).
Each --set is passed to every run.
"""
import csv, json, os, shutil, signal, subprocess, sys, tempfile

# Cumulative sums over pairs or particles: summed per rank, then over ranks.
TALLIES = {"dissipated_damping", "dissipated_friction", "released_bonds", "work_boundaries",
           "work_gravity", "energy_error"}


def mpirun(n, args, ok=(0,)):
    cmd = ["mpirun", "--oversubscribe", "--allow-run-as-root", "-np", str(n)] + args
    env = dict(os.environ, OMP_NUM_THREADS="1")
    r = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode not in ok:
        sys.exit("failed (%d): %s\n%s" % (r.returncode, " ".join(cmd), r.stdout))
    return r.stdout


def mpirun_interrupted(n, args, text):
    """mpirun -np N ARGS, sent SIGUSR1 when its output shows TEXT: the
    signal Open MPI forwards to every rank without ending the job."""
    cmd = ["mpirun", "--oversubscribe", "--allow-run-as-root", "-np", str(n)] + args
    env = dict(os.environ, OMP_NUM_THREADS="1")
    p = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    said, sent = [], False
    for line in p.stdout:
        said.append(line)
        if not sent and text in line:
            p.send_signal(signal.SIGUSR1)
            sent = True
    p.wait()
    if not sent or p.returncode != 4 or "interrupted by SIGUSR1" not in "".join(said):
        sys.exit("not interrupted by SIGUSR1 after '%s' (status %d): %s\n%s" %
                 (text, p.returncode, " ".join(cmd), "".join(said)))


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


# summary.json entries of the run rather than the specimen.
RUN_KEYS = {"wall_time_s", "wall_time_shell_steps_s", "particle_steps_per_s",
            "lateral_boundary_time_fraction", "contact_list_builds", "checkpoints", "distributed",
            "case"}


def summary_failures(a, b, scale, path="summary.json"):
    if isinstance(a, dict) and isinstance(b, dict):
        failures = []
        for k in sorted(set(a) | set(b)):
            if k in RUN_KEYS:
                continue
            if k not in a or k not in b:
                failures.append("%s: %s only in one run" % (path, k))
            elif k in TALLIES and not isinstance(a[k], (dict, list)):
                if abs(float(a[k]) - float(b[k])) > 1e-9 * scale:
                    failures.append("%s/%s: %s vs %s" % (path, k, a[k], b[k]))
            else:
                failures += summary_failures(a[k], b[k], scale, path + "/" + k)
        return failures
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        return [f for i, (x, y) in enumerate(zip(a, b))
                for f in summary_failures(x, y, scale, "%s[%d]" % (path, i))]
    return [] if a == b else ["%s: %s vs %s" % (path, a, b)]


def traffic_failures(serial, dist, ranks, whole_run):
    s, d = (json.load(open(os.path.join(x, "summary.json"))) for x in (serial, dist))
    particles = s["particles"] if "particles" in s else s["specimen"]["particles"]
    t = d.get("distributed")
    if not t or t["ranks"] != ranks or len(t["per_rank"]) != ranks:
        return ["summary.json: no traffic of %d ranks: %s" % (ranks, t)]
    rows = t["per_rank"]
    failures = []
    if sum(r["owned"] for r in rows) != particles:
        failures.append("owned %s, %d particles" % ([r["owned"] for r in rows], particles))
    if len({r["steps"] for r in rows}) != 1 or rows[0]["steps"] == 0:
        failures.append("steps per rank %s" % [r["steps"] for r in rows])
    for k in ("ghost_bytes_per_step", "output_bytes_per_step"):
        for r in rows:
            total = r[k] * r["steps"]
            if abs(total - 72 * round(total / 72)) > 1e-6 * max(total, 1):
                failures.append("%s %s is not whole records of 72 B" % (k, r[k]))
    # Every step of the run decomposed, a triaxial specimen's generation
    # and the shear-wave probes' steps (undone after each) included (a
    # restarted run counts its own steps only).
    probed = sum(p["steps"] for p in d.get("swave", {}).get("probes", []))
    if whole_run and "steps" in d and rows[0]["steps"] != d["steps"] + probed:
        failures.append("%d of the run's %d steps and its probes' %d decomposed" %
                        (rows[0]["steps"], d["steps"], probed))
    if ranks == 1 and (rows[0]["ghosts"] or rows[0]["ghost_bytes_per_step"]):
        failures.append("one rank holds ghosts: %s" % rows[0])
    return failures


SIZES = {"Float64": 8, "Int64": 8, "UInt64": 8, "Int32": 4, "UInt8": 1}


def vtu_records(path):
    """The points of a .vtu as hashable records: for a binary particle file,
    id -> the bytes of every point array; for an ASCII bonds file, a sorted
    list of each cell's two points and cell data as text."""
    import base64, struct
    import xml.etree.ElementTree as ET
    piece = ET.parse(path).getroot().find("UnstructuredGrid/Piece")
    if piece.find("CellData") is not None:  # bonds: line cells
        pts = piece.find("Points/DataArray").text.split()
        cols = [a.text.split() for a in piece.find("CellData")]
        n = int(piece.get("NumberOfCells"))
        return sorted(tuple(pts[6 * c:6 * c + 6]) + tuple(col[c] for col in cols)
                      for c in range(n))
    arrays = list(piece.find("PointData")) + [piece.find("Points/DataArray")]
    n = int(piece.get("NumberOfPoints"))
    cols, ids = [], None
    for a in arrays:
        raw = base64.b64decode(a.text.strip())
        data = raw[4:4 + struct.unpack("<I", raw[:4])[0]]
        w = SIZES[a.get("type")] * int(a.get("NumberOfComponents", "1"))
        col = [data[w * k:w * (k + 1)] for k in range(n)]
        if a.get("Name") == "id":
            ids = [struct.unpack("<q", c)[0] for c in col]
        cols.append(col)
    return {ids[k]: tuple(c[k] for c in cols) for k in range(n)}


def snapshot_records(path, name):
    """vtu_records() of a .vtu, or of the pieces of a .pvtu together, with
    the number of pieces (None for a .vtu); the records are None when a grain
    is in two pieces."""
    import xml.etree.ElementTree as ET
    if not path.endswith(".pvtu"):
        return vtu_records(path), None
    sources = [s.get("Source") for s in ET.parse(path).getroot().iter("Piece")]
    union = {} if name == "particles" else []
    for src in sources:
        r = vtu_records(os.path.join(os.path.dirname(path), src))
        if name == "bonds":
            union += r
        elif set(r) & set(union):
            return None, len(sources)
        else:
            union.update(r)
    return (sorted(union) if name == "bonds" else union), len(sources)


def snapshot_failures(serial, dist):
    """Every dataset and attribute of snapshots.h5 (grains, contacts, bonds;
    a shear-wave probe's snapshots too) the same bits as the serial run's:
    h5diff without a tolerance (hdf5-tools, scripts/setup)."""
    pa, pb = (os.path.join(x, "snapshots.h5") for x in (serial, dist))
    if not os.path.exists(pa):
        return []
    if not shutil.which("h5diff"):
        return ["h5diff not found (hdf5-tools: scripts/setup installs it)"]
    r = subprocess.run(["h5diff", pa, pb], stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        said = [l for l in r.stdout.splitlines() if l.startswith(("dataset:", "attribute:"))
                or "differences found" in l or "rror" in l]
        return ["snapshots.h5 differs from the serial run's: " + "; ".join(said[:8])]
    return []


def paraview_failures(serial, dist, ranks, restarted):
    """The distributed run's ParaView series: every snapshot in pieces, one
    per rank of the run that wrote it (`ranks`: the rank counts allowed;
    bonds: and one piece of the broken ones), which together hold the serial
    run's .vtu of the same time. A restarted particles-from-file run begins
    its series anew with the checkpoint's state, which the serial run has
    not written: when `restarted`, snapshots pair by time."""
    import xml.etree.ElementTree as ET
    failures = []
    for name in ("particles", "bonds"):
        pa, pb = (os.path.join(x, "vtk", name + ".pvd") for x in (serial, dist))
        if not os.path.exists(pa):
            continue
        ea, eb = ([(d.get("timestep"), d.get("file")) for d in ET.parse(p).getroot().iter("DataSet")]
                  for p in (pa, pb))
        if restarted:
            at = dict(ea)
            eb = [(t, f) for t, f in eb if t in at]
            ea = [(t, at[t]) for t, _ in eb]
        if [t for t, _ in ea] != [t for t, _ in eb] or not eb:
            failures.append("%s.pvd: times %s serially, %s distributed" % (name, ea, eb))
            continue
        # Nothing past the series (a restart removes what followed its checkpoint).
        listed = sum(1 for _ in ET.parse(pb).getroot().iter("DataSet"))
        stale = [f for f in os.listdir(os.path.join(dist, "vtk"))
                 if f.startswith(name + "_") and
                 int(f[len(name) + 1:].split(".")[0]) >= listed]
        if stale:
            failures.append("vtk/: %s beyond %s.pvd" % (sorted(stale), name))
        for (t, fa), (_, fb) in zip(ea, eb):
            ra, _ = snapshot_records(os.path.join(serial, "vtk", fa), name)
            rb, pieces = snapshot_records(os.path.join(dist, "vtk", fb), name)
            if not restarted and pieces is None:
                failures.append("%s: not in pieces" % fb)
            if pieces is not None and pieces - (name == "bonds") not in ranks:
                failures.append("%s: %d pieces on %s ranks" % (fb, pieces, ranks))
            if rb is None:
                failures.append("%s: grains in two pieces" % fb)
            elif ra != rb:
                failures.append("%s: differs from the serial %s" % (fb, fa))
    return failures


def main():
    cemdem, case, ranks = sys.argv[1], sys.argv[2], int(sys.argv[3])
    restart_from = stop = signal_after = None
    if "--restart-from" in sys.argv:
        restart_from = int(sys.argv[sys.argv.index("--restart-from") + 1])
        if "--signal-after" in sys.argv:
            signal_after = sys.argv[sys.argv.index("--signal-after") + 1]
        else:
            stop = int(sys.argv[sys.argv.index("--stop") + 1])
    # --set KEY=VALUE, any number: for every run of the case.
    run = [cemdem, "run", case]
    for k, a in enumerate(sys.argv):
        if a == "--set":
            run += ["--set", sys.argv[k + 1]]
    from_sorted = None
    if "--from-sorted-serial" in sys.argv:
        from_sorted = int(sys.argv[sys.argv.index("--from-sorted-serial") + 1])
    tmp = tempfile.mkdtemp(prefix="cemdem_mpi_")
    try:
        serial, dist = os.path.join(tmp, "serial"), os.path.join(tmp, "dist")
        sort = ["--set", "Neighbor search/sort interval=5"] if from_sorted else []
        stop_serial = ["--stop-after-steps", str(from_sorted)] if from_sorted else []
        r = subprocess.run(run + ["-o", serial, "--quiet"] + sort + stop_serial,
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if r.returncode != (3 if from_sorted else 0):
            sys.exit("serial run failed:\n" + r.stdout)
        if from_sorted:
            shutil.copytree(serial, dist)
            for d, n in ((serial, 1), (dist, ranks)):
                mpirun(n, run + ["-o", d, "--quiet", "--restart",
                           os.path.join(d, "checkpoint.h5")] + sort)
        elif signal_after:
            mpirun_interrupted(restart_from, run + ["-o", dist], signal_after)
            summary = json.load(open(os.path.join(dist, "summary.json")))
            if summary.get("status") != "interrupted" or summary.get("signal") != "SIGUSR1":
                sys.exit("summary.json of the interrupted run: status %s, signal %s" %
                         (summary.get("status"), summary.get("signal")))
            stop = summary.get("interrupted_at_step")
        elif restart_from:
            mpirun(restart_from, run + ["-o", dist, "--quiet",
                                  "--stop-after-steps", str(stop)], ok=(3,))
            # At the step asked for, not at the next history row (a triaxial
            # run's summary says where; a particles-from-file run writes none).
            stopped = os.path.join(dist, "summary.json")
            at = json.load(open(stopped))["checkpoints"]["step"] if os.path.exists(stopped) else stop
            if at != stop:
                sys.exit("--stop-after-steps %d under mpirun wrote its checkpoint at step %d"
                         % (stop, at))
        if restart_from:
            mpirun(ranks, run + ["-o", dist, "--quiet", "--restart",
                           os.path.join(dist, "checkpoint.h5")])
        elif not from_sorted:
            said = mpirun(ranks, run + ["-o", dist, "--quiet"])
        failures = []
        if "--expect" in sys.argv:
            text = sys.argv[sys.argv.index("--expect") + 1]
            if restart_from or text not in said:
                failures.append("the distributed run did not say '%s':\n%s" % (text, said))
        # The shear-wave probes' results and waveforms too (a restarted run
        # writes the whole series, the probes before its checkpoint included).
        probes = ["vs.csv"] + [os.path.join("swave", f) for f in
                               sorted(os.listdir(os.path.join(serial, "swave")))
                               if f.endswith(".csv")] \
            if os.path.isdir(os.path.join(serial, "swave")) else []
        for name in ["final_state.csv", "bond_events.csv"] + probes:
            a, b = os.path.join(serial, name), os.path.join(dist, name)
            if not os.path.exists(a):
                continue
            if not os.path.exists(b):
                failures.append(name + " is missing")
                continue
            la, lb = open(a, "rb").read().splitlines(), open(b, "rb").read().splitlines()
            # A restarted run's bond events start after the last history row
            # before the checkpoint: the serial run's last ones.
            if restart_from and name == "bond_events.csv":
                la = la[:1] + la[len(la) - len(lb) + 1:]
            if la != lb:
                failures.append(name + " differs")
        failures += traffic_failures(serial, dist, ranks, not restart_from and not from_sorted)
        failures += paraview_failures(serial, dist, {ranks, restart_from or ranks},
                                      bool(restart_from or from_sorted))
        if not restart_from and not from_sorted:
            failures += snapshot_failures(serial, dist)
        ha, hb = rows(os.path.join(serial, "history.csv")), rows(os.path.join(dist, "history.csv"))
        # A restarted run's history starts with a row at the checkpoint's
        # step, which the serial run may not have written: rows by step.
        by_step = {r["step"]: r for r in ha}
        if restart_from:
            hb = [r for r in hb if r["step"] in by_step]
            ha = [by_step[r["step"]] for r in hb]
        scale = max(abs(float(r[k])) for r in ha for k in
                    ("kinetic_translational", "strain_pairs", "dissipated_friction"))
        for ra, rb in zip(ha, hb):
            for k in ra:
                if k in TALLIES:
                    if abs(float(ra[k]) - float(rb[k])) > 1e-9 * scale:
                        failures.append("step %s: %s %s vs %s" % (ra["step"], k, ra[k], rb[k]))
                elif ra[k] != rb[k]:
                    failures.append("step %s: %s %s vs %s" % (ra["step"], k, ra[k], rb[k]))
        if len(ha) != len(hb) or not hb:
            failures.append("history rows: %d serial, %d distributed" % (len(ha), len(hb)))
        if not restart_from and not from_sorted:
            sa, sb = (json.load(open(os.path.join(x, "summary.json"))) for x in (serial, dist))
            failures += summary_failures(sa, sb, scale)
            # The checkpoints of an interval at the serial run's steps.
            ca, cb = sa.get("checkpoints", {}), sb.get("checkpoints", {})
            if (ca.get("writes"), ca.get("step")) != (cb.get("writes"), cb.get("step")):
                failures.append("checkpoints: %s writes, the last at step %s, serially; %s and %s "
                                "distributed" % (ca.get("writes"), ca.get("step"),
                                                 cb.get("writes"), cb.get("step")))
        if failures:
            sys.exit("\n".join(failures[:20]))
        print("same trajectory: %s on %d ranks%s" % (
            os.path.basename(case), ranks,
            " (restarted from %d ranks at step %d)" % (restart_from, stop) if restart_from else
            " (continuing a sorted serial run's step %d, as on 1 rank)" % from_sorted
            if from_sorted else ""))
    finally:
        shutil.rmtree(tmp)


main()
