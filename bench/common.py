"""Running the apps for the bench studies: one run per output directory, its summary.json and
curve.csv read back, a finished run reused unless asked to run again."""
import csv
import json
import os
import subprocess
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def run_app(build, app, out, opts, ranks=1, rerun=False, options_file=None):
    """Runs build/apps/<app> with -output_dir out; returns its summary with the command and wall."""
    summary = os.path.join(out, "summary.json")
    if os.path.exists(summary) and not rerun:  # a finished run of an earlier sitting
        with open(summary) as f:
            s = json.load(f)
        if "_cmd" in s:
            return s
    cmd = [os.path.join(build, "apps", app)]
    if options_file:
        cmd += ["-options_file", options_file]
    cmd += ["-output_dir", out] + list(opts)
    if ranks > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "-n", str(ranks)] + cmd
    t0 = time.time()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(summary) as f:
        s = json.load(f)
    s["_wall"] = time.time() - t0
    s["_cmd"] = " ".join(os.path.relpath(c, ROOT) if c.startswith(build) else c for c in cmd)
    with open(summary, "w") as f:
        json.dump(s, f)
    return s


def read_rows(path, text_keys):
    """A study's rows kept in its csv: the numbers as floats (empty: None), the columns in text_keys
    as text; none if there is no file yet."""
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return [{k: (v if k in text_keys else float(v) if v else None) for k, v in r.items()} for r in csv.DictReader(f)]


def read_curve(out):
    """The path of a sphere or indent run: rows of curve.csv with the numbers as floats."""
    with open(os.path.join(out, "curve.csv")) as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k in r:
            if k != "branch":
                r[k] = float(r[k])
    return rows


def rel(a, b):
    """How much larger (+) or smaller (-) |a| is than |b|, relative to |b|."""
    return (abs(a) - abs(b)) / abs(b)


def measured(json_path, from_json, measure):
    """The study's results: read back from json_path, or measured now and kept there."""
    if from_json:
        with open(json_path) as f:
            return json.load(f)
    results = measure()
    with open(json_path, "w") as f:
        json.dump(results, f, indent=1)
    return results


def write_result(name, text):
    """bench/results/<name>, also printed."""
    with open(os.path.join(HERE, "results", name), "w") as f:
        f.write(text)
    print(text)
