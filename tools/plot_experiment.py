#!/usr/bin/python3
"""The paper's figures of a `herd experiment` folder, as PNG files in <folder>/figures/.

    /usr/bin/python3 tools/plot_experiment.py logs/exp_a_flat/<name>

Reads experiment.json (methods, seeds, runs, task names), each run's curriculum.csv and stages.csv
(written per curriculum stage by the training loop, rl/runner/stage_log.h) and its last
model_<it>_eval.csv (herd eval). Draws, with Debian's python3-matplotlib:
  reward_per_task.png     per-task episodic reward vs iteration: mean over seeds, min-max band
  sampling_heatmap.png    task-sampling distribution (task x iteration), one panel per method, seed mean
  epte_sp.png             EPTE-SP of v_x and w_z per task: bars = mean over seeds, error bars = min / max
  success_rate.png        success rate vs iteration (training episodes), mean and min-max over seeds
  success_set_reward.png  mean episodic reward on the success set (the tasks the reference method,
                          LP-ACRL when present, solves in the eval of at least half its seeds)
With more than 16 tasks (experiment C) the per-task panels and bars group the tasks by the first task
dimension (e.g. the |v_x*| cells) and show the mean over each group.
"""
import csv
import glob
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

LABELS = {"lp": "LP-ACRL", "alp": "ALP", "plr": "PLR", "lrpc": "LRPC", "sc": "SC", "uniform": "Uniform"}
COLORS = {"lp": "tab:red", "alp": "tab:blue", "plr": "tab:green", "lrpc": "tab:purple", "sc": "tab:orange",
          "uniform": "tab:gray"}
MAX_PANELS = 16


def fail(msg):
    sys.stderr.write("plot_experiment: " + msg + "\n")
    sys.exit(1)


def read_csv(path):
    if not os.path.exists(path):
        fail("missing " + path)
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(s):
    return float(s) if s not in ("", None) else math.nan


def load_run(root, run, num_tasks):
    d = os.path.join(root, run["dir"])
    rows = read_csv(os.path.join(d, "curriculum.csv"))
    its = sorted({int(r["iteration"]) for r in rows})
    index = {it: i for i, it in enumerate(its)}
    shape = (len(its), num_tasks)
    prob, reward, success = np.full(shape, math.nan), np.full(shape, math.nan), np.full(shape, math.nan)
    for r in rows:
        i, t = index[int(r["iteration"])], int(r["task"])
        if t >= num_tasks:
            fail("%s: task %d outside the %d tasks of experiment.json" % (d, t, num_tasks))
        prob[i, t] = num(r["probability"])
        reward[i, t] = num(r["mean_reward"])
        success[i, t] = num(r["success"])
    st = read_csv(os.path.join(d, "stages.csv"))
    evals = glob.glob(os.path.join(d, "model_*_eval.csv"))
    ev = None
    if evals:
        last = max(evals, key=lambda p: int(re.search(r"model_(\d+)_eval\.csv$", p).group(1)))
        ev = read_csv(last)
    return {
        "iterations": np.array(its, dtype=float),
        "prob": prob,
        "reward": reward,
        "success": success,
        "stage_it": np.array([int(r["iteration"]) for r in st], dtype=float),
        "success_rate": np.array([num(r["success_rate"]) for r in st]),
        "eval": ev,
    }


def ffill(a):
    """Forward-fill NaNs along axis 0 (a task without episodes in a stage keeps its last value)."""
    out = a.copy()
    for i in range(1, out.shape[0]):
        m = np.isnan(out[i])
        out[i, m] = out[i - 1, m]
    return out


def band(ax, x, ys, method):
    """Mean over seeds (rows of ys) with the min-max band."""
    ys = np.asarray(ys)
    with np.errstate(all="ignore"):
        import warnings
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", category=RuntimeWarning)
            mean, lo, hi = np.nanmean(ys, 0), np.nanmin(ys, 0), np.nanmax(ys, 0)
    ax.plot(x, mean, color=COLORS.get(method), label=LABELS.get(method, method), lw=1.5)
    if ys.shape[0] > 1:
        ax.fill_between(x, lo, hi, color=COLORS.get(method), alpha=0.2, lw=0)


def short_names(names):
    """Task names without the tokens every task shares (experiment B: only the terrain type)."""
    common = set(names[0].split(" "))
    for n in names[1:]:
        common &= set(n.split(" "))
    out = [" ".join(tok for tok in n.split(" ") if tok not in common) for n in names]
    return [o if o else n for o, n in zip(out, names)]


def groups_of(names):
    """Panels: each task (<= MAX_PANELS tasks) or the tasks grouped by their first name token."""
    if len(names) <= MAX_PANELS:
        return [("%d: %s" % (t, n), [t]) for t, n in enumerate(short_names(names))]
    order, members = [], {}
    for t, n in enumerate(names):
        key = n.split(" ")[0]
        if key not in members:
            order.append(key)
            members[key] = []
        members[key].append(t)
    return [(k + " (mean of %d tasks)" % len(members[k]), members[k]) for k in order]


def panel_grid(n):
    cols = min(4, n)
    rows = int(math.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.0 * rows), squeeze=False)
    for k in range(n, rows * cols):
        axes.flat[k].set_visible(False)
    # the x label on the lowest panel of each column
    for k in range(n):
        if k + cols >= n:
            axes.flat[k].set_xlabel("iteration")
    return fig, axes


def mean_over(a, tasks):
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", category=RuntimeWarning)
        return np.nanmean(a[:, tasks], axis=1)


def common_len(runs):
    return min(r["reward"].shape[0] for r in runs)


def plot_rewards(out, exp, data, names):
    groups = groups_of(names)
    fig, axes = panel_grid(len(groups))
    empty = 0
    for g, (title, tasks) in enumerate(groups):
        ax = axes.flat[g]
        drawn = 0
        for m, runs in data.items():
            n = common_len(runs)
            x = runs[0]["iterations"][:n]
            ys = [mean_over(ffill(r["reward"][:n]), tasks) for r in runs]
            if not np.isfinite(np.asarray(ys, dtype=float)).any():
                continue  # no finished episode of these tasks in any stage yet
            band(ax, x, ys, m)
            drawn += 1
        if not drawn:
            empty += 1
            ax.text(0.5, 0.5, "no finished episode of these tasks yet", ha="center", va="center",
                    transform=ax.transAxes, fontsize=8, color="0.4")
            ax.set_xticks([])
            ax.set_yticks([])
        ax.set_title(title, fontsize=9)
        ax.grid(alpha=0.3)
    for ax in axes[:, 0]:
        ax.set_ylabel("episodic reward")
    for ax in axes.flat:
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
            break
    fig.suptitle("%s: per-task episodic reward (mean over seeds, band = min-max)" % exp)
    fig.tight_layout()
    path = os.path.join(out, "reward_per_task.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    if empty:
        print("%s: %d of %d panels have no finished episode yet (the panels say so)" % (path, empty, len(groups)))
    return path


def plot_heatmaps(out, exp, data, names):
    methods = list(data)
    panel_h = 2.2 if len(names) <= MAX_PANELS else 3.5
    fig, axes = plt.subplots(len(methods), 1, figsize=(10, 1.0 + panel_h * len(methods)), squeeze=False,
                             constrained_layout=True)
    vmax = 0.0
    mats = {}
    for m, runs in data.items():
        n = common_len(runs)
        mats[m] = (np.nanmean(np.stack([r["prob"][:n] for r in runs]), axis=0), runs[0]["iterations"][:n])
        if mats[m][0].size:
            vmax = max(vmax, float(np.nanmax(mats[m][0])))
    im = None
    for k, m in enumerate(methods):
        ax = axes[k, 0]
        mat, x = mats[m]
        if not mat.size:
            ax.text(0.5, 0.5, "%s: no curriculum stage closed yet" % LABELS.get(m, m), ha="center", va="center",
                    transform=ax.transAxes, fontsize=8, color="0.4")
            ax.set_xticks([])
            ax.set_yticks([])
            continue
        x0 = 0.0
        x1 = float(x[-1]) if len(x) else 1.0
        im = ax.imshow(mat.T, aspect="auto", origin="lower", interpolation="nearest", cmap="viridis", vmin=0.0, vmax=vmax,
                       extent=(x0, x1, -0.5, len(names) - 0.5))
        ax.set_ylabel("task")
        ax.set_title("%s (mean over %d seed%s)" % (LABELS.get(m, m), len(data[m]), "s" if len(data[m]) > 1 else ""), fontsize=9)
        if len(names) <= MAX_PANELS:
            ax.set_yticks(range(len(names)))
            ax.set_yticklabels(["%d: %s" % (t, n) for t, n in enumerate(short_names(names))], fontsize=7)
    axes[-1, 0].set_xlabel("iteration")
    if im is not None:
        fig.colorbar(im, ax=axes[:, 0].tolist(), label="sampling probability")
    fig.suptitle("%s: task-sampling distribution" % exp)
    path = os.path.join(out, "sampling_heatmap.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def eval_matrix(runs, column, num_tasks):
    """seeds x tasks of an eval column (NaN for tasks not evaluated)."""
    mats = []
    for r in runs:
        v = np.full(num_tasks, math.nan)
        for row in r["eval"] or []:
            v[int(row["task"])] = num(row[column])
        mats.append(v)
    return np.stack(mats)


def plot_epte(out, exp, data, names):
    groups = groups_of(names)
    methods = [m for m in data if all(r["eval"] for r in data[m])]
    if not methods:
        return None
    fig, axes = plt.subplots(2, 1, figsize=(max(8, 0.9 * len(groups) * max(1, len(methods)) / 2 + 4), 7), squeeze=False)
    width = 0.8 / len(methods)
    for p, (column, label) in enumerate((("epte_sp_vx", "EPTE-SP of v_x"), ("epte_sp_wz", "EPTE-SP of w_z"))):
        ax = axes[p, 0]
        for k, m in enumerate(methods):
            mat = eval_matrix(data[m], column, len(names))  # seeds x tasks
            per_seed = np.stack([mean_over(mat, tasks) for _, tasks in groups], axis=1)  # seeds x groups
            mean, lo, hi = per_seed.mean(0), per_seed.min(0), per_seed.max(0)
            x = np.arange(len(groups)) + (k - (len(methods) - 1) / 2) * width
            ax.bar(x, 100 * mean, width, color=COLORS.get(m), label=LABELS.get(m, m),
                   yerr=[100 * (mean - lo), 100 * (hi - mean)], capsize=2, error_kw={"lw": 0.8})
        ax.set_xticks(range(len(groups)))
        ax.set_xticklabels([g[0] for g in groups], rotation=30, ha="right", fontsize=8)
        ax.set_ylabel(label + " [%]")
        ax.grid(axis="y", alpha=0.3)
    axes[0, 0].legend(fontsize=8, ncol=len(methods))
    fig.suptitle("%s: EPTE-SP per task (bars = mean over seeds, error bars = min / max)" % exp)
    fig.tight_layout()
    path = os.path.join(out, "epte_sp.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_success_rate(out, exp, data):
    fig, ax = plt.subplots(figsize=(7, 4))
    for m, runs in data.items():
        n = min(len(r["stage_it"]) for r in runs)
        evals = [float(np.mean([int(row["success"]) for row in r["eval"]])) for r in runs if r["eval"]]
        band(ax, runs[0]["stage_it"][:n], [r["success_rate"][:n] for r in runs], m)
        if evals:
            ax.lines[-1].set_label("%s (eval: %.2f)" % (LABELS.get(m, m), float(np.mean(evals))))
    ax.set_xlabel("iteration")
    ax.set_ylabel("success rate")
    ax.set_ylim(-0.02, 1.02)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("%s: success rate (training episodes; > 900 alive steps, EPTE-SP v_x and w_z < 30%%)" % exp, fontsize=9)
    fig.tight_layout()
    path = os.path.join(out, "success_rate.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_success_set(out, exp, data, names, ref):
    fig, ax = plt.subplots(figsize=(7, 4))
    ref_runs = [r for r in data.get(ref, []) if r["eval"]]
    tasks = []
    if ref_runs:
        votes = eval_matrix(ref_runs, "success", len(names))
        tasks = [t for t in range(len(names)) if np.nansum(votes[:, t]) >= len(ref_runs) / 2.0]
    if tasks:
        for m, runs in data.items():
            n = common_len(runs)
            band(ax, runs[0]["iterations"][:n], [mean_over(ffill(r["reward"][:n]), tasks) for r in runs], m)
        ax.legend(fontsize=8)
    else:
        ax.text(0.5, 0.5, "the success set of %s is empty" % LABELS.get(ref, ref), ha="center", va="center",
                transform=ax.transAxes)
    ax.set_xlabel("iteration")
    ax.set_ylabel("episodic reward")
    ax.grid(alpha=0.3)
    ax.set_title("%s: mean reward on the success set of %s (%d of %d tasks)" % (exp, LABELS.get(ref, ref), len(tasks), len(names)),
                 fontsize=9)
    fig.tight_layout()
    path = os.path.join(out, "success_set_reward.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def write_task_table(root, data, names):
    """tasks.csv: per method and task, the eval's EPTE-SP of v_x and survival over seeds (mean, min, max)."""
    rows = ["method,seeds,task,name,epte_sp_vx_mean,epte_sp_vx_min,epte_sp_vx_max,"
            "survival_mean,survival_min,survival_max"]
    for m, runs in data.items():
        if not all(r["eval"] for r in runs):
            continue
        vx = eval_matrix(runs, "epte_sp_vx", len(names))
        sv = eval_matrix(runs, "survival", len(names))
        for t, name in enumerate(names):
            if np.isnan(vx[:, t]).all():
                continue
            cells = [vx[:, t].mean(), vx[:, t].min(), vx[:, t].max(), sv[:, t].mean(), sv[:, t].min(), sv[:, t].max()]
            rows.append("%s,%d,%d,\"%s\",%s" % (m, len(runs), t, name, ",".join("%.6g" % c for c in cells)))
    path = os.path.join(root, "tasks.csv")
    with open(path, "w") as f:
        f.write("\n".join(rows) + "\n")
    return path


def main():
    if len(sys.argv) != 2:
        fail("usage: plot_experiment.py <experiment folder>")
    root = sys.argv[1]
    mpath = os.path.join(root, "experiment.json")
    if not os.path.exists(mpath):
        fail("no experiment.json in " + root)
    with open(mpath) as f:
        exp = json.load(f)
    names = exp["task_names"]
    data = {}
    for run in exp["runs"]:
        data.setdefault(run["method"], []).append(load_run(root, run, len(names)))
    if not data:
        fail("experiment.json of %s lists no finished runs" % root)
    out = os.path.join(root, "figures")
    os.makedirs(out, exist_ok=True)
    title = exp.get("experiment_name", os.path.basename(root))
    paths = [plot_rewards(out, title, data, names), plot_heatmaps(out, title, data, names),
             plot_epte(out, title, data, names), plot_success_rate(out, title, data),
             plot_success_set(out, title, data, names, exp.get("reference_method", "lp"))]
    paths.append(write_task_table(root, data, names))
    for p in paths:
        if p:
            print("wrote " + p)


if __name__ == "__main__":
    main()
