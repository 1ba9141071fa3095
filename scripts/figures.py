#!/usr/bin/python3
"""Plots docs/figures/*.png from the sightline-sim CSVs scripts/figures.sh writes.

    /usr/bin/python3 scripts/figures.py CSV_DIR OUT_DIR

CSV_DIR holds NAME.csv (sightline-sim --csv), NAME.log (its summary on stdout), NAME.err and
NAME.rc (its exit status: 0, or 3 = left the regular set) for every run figures.sh makes.
Prints progress and the numbers docs/figures.md quotes. Deterministic: same CSVs, same PNGs.
"""
import io
import os
import re
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from PIL import Image  # matplotlib's own dependency (python3-pil)
except ImportError as e:  # pragma: no cover
    sys.exit(f"figures.py: {e}; install the Debian package python3-matplotlib "
             "and run this with /usr/bin/python3")

plt.rcParams.update({
    "svg.hashsalt": "sightline",
    "figure.dpi": 100,
    "savefig.dpi": 100,
    "font.size": 9.5,
    "axes.titlesize": 10,
    "legend.fontsize": 8.5,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "lines.linewidth": 1.6,
})

# The regular set (docs/laws.md, "Regular set"): the defaults of every built-in scenario.
MIN_S3 = 0.05
MIN_RHO = 0.05
# Paper, Sec. IV (Fig. 1).
Z0, R_ARC, TH0, TH1 = 0.58, 0.9, 20.0, 150.0

C_K0, C_K5 = "tab:blue", "tab:orange"
C_LEVEL, C_ATTRACT, C_REF = "tab:green", "tab:purple", "0.55"
C_LEE, C_STATION = "tab:brown", "tab:red"

REQUIRED = ["t", "x", "y", "z", "vx", "vy", "vz", "qw", "qx", "qy", "qz", "f", "tau1", "tau2",
            "tau3", "e_pt", "e_z", "mu_z", "rho", "s3"]


class Run:
    def __init__(self, csv_dir, name):
        self.name = name
        base = os.path.join(csv_dir, name)
        with open(base + ".csv") as fh:
            header = fh.readline().strip().split(",")
        missing = [c for c in REQUIRED if c not in header]
        if missing:
            sys.exit(f"figures.py: {base}.csv lacks columns {missing} (header: {header})")
        data = np.loadtxt(base + ".csv", delimiter=",", skiprows=1, ndmin=2)
        self.d = {c: data[:, i] for i, c in enumerate(header)}
        self.t = self.d["t"]
        with open(base + ".rc") as fh:
            self.rc = int(fh.read().strip())
        with open(base + ".err") as fh:
            self.err = fh.read().strip()
        with open(base + ".log") as fh:
            first = fh.readline()
        m = re.match(r"scenario (\S+)\s+law (\S+)\s+dt (\S+) s\s+gains (.*?)(?:\s+wind .*)?$", first.strip())
        if not m:
            sys.exit(f"figures.py: cannot parse the summary line of {base}.log: {first!r}")
        self.scenario, self.law, self.dt = m.group(1), m.group(2), float(m.group(3))
        toks = m.group(4).split()
        self.gains = {toks[i]: float(toks[i + 1]) for i in range(0, len(toks) - 1, 2)}
        self.left = self.rc == 3
        self.t_end = float(self.t[-1])

    def __getitem__(self, col):
        return self.d[col]

    def gain_text(self):
        """k_z=5, k_yaw=k_pitch=0 ; or k=4, λ=4 when a whole family shares one value."""
        parts = []
        for fam, sym in (("k_", "k"), ("lambda_", "λ")):
            keys = [k for k in self.gains if k.startswith(fam)]
            if not keys:
                continue
            vals = {self.gains[k] for k in keys}
            if len(vals) == 1 and len(keys) > 1:
                parts.append(f"{sym}={fmt(vals.pop())}")
                continue
            groups = {}
            for k in keys:
                groups.setdefault(self.gains[k], []).append(k.replace("lambda_", "λ_"))
            parts.extend("=".join(ks) + f"={fmt(v)}" for v, ks in groups.items())
        return ", ".join(parts)

    def label(self, what=None):
        s = what or f"{self.law} ({self.gain_text()})"
        if self.left:
            s += f" - left regular set at t = {self.t_end:.3f} s"
        return s


def fmt(v):
    return f"{v:g}"


def floor_log(y, floor):
    """|y| with exact zeros (and anything below the floor) drawn at the floor of a log axis."""
    a = np.abs(np.asarray(y, dtype=float))
    return np.where(a < floor, floor, a)


def mark_end(ax, run, y, color):
    """An x at the last state of a run that left the regular set, and a dotted vertical line."""
    if run.left:
        ax.axvline(run.t_end, color=color, ls=":", lw=1.0)
        ax.plot([run.t_end], [y[-1]], "x", color=color, ms=8, mew=2)


def first_time(t, cond):
    idx = np.flatnonzero(cond)
    return float(t[idx[0]]) if idx.size else None


def period(t, y, t0=5.0):
    """Mean period of the oscillation of y after t0 (upward crossings of its mean)."""
    m = t > t0
    yy = y[m] - y[m].mean()
    up = t[m][1:][np.diff(np.sign(yy)) > 0]
    return float(np.mean(np.diff(up))) if up.size > 2 else None


def settle_time(t, y, tol):
    """First time after which |y| stays below tol (None if it never does)."""
    above = np.flatnonzero(np.abs(y) >= tol)
    if above.size == 0:
        return float(t[0])
    if above[-1] == len(y) - 1:
        return None
    return float(t[above[-1] + 1])


# ---------------------------------------------------------------------------------- geometry

def quat_to_R(qw, qx, qy, qz):
    """Body -> world rotation of a Hamilton unit quaternion (scalar first)."""
    return np.array([
        [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qw * qz), 2 * (qx * qz + qw * qy)],
        [2 * (qx * qy + qw * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qw * qx)],
        [2 * (qx * qz - qw * qy), 2 * (qy * qz + qw * qx), 1 - 2 * (qx * qx + qy * qy)],
    ])


def paper_frame(p):
    """The paper's frame: b1 = -p/|p|; b3 in the vertical plane of p, normal to b1, pointing up;
    b2 = b3 x b1."""
    e3 = np.array([0.0, 0.0, 1.0])
    b1 = -p / np.linalg.norm(p)
    b3 = e3 - (e3 @ b1) * b1
    b3 /= np.linalg.norm(b3)
    b2 = np.cross(b3, b1)
    return np.column_stack([b1, b2, b3])


def save(fig, out_dir, name, counter):
    """PNG without a Software/date chunk, on a 256-colour palette (3x smaller, same look)."""
    path = os.path.join(out_dir, name)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
    plt.close(fig)
    buf.seek(0)
    img = Image.open(buf).convert("RGB")
    img.quantize(colors=256, dither=Image.Dither.NONE).save(path, optimize=True)
    counter[0] += 1
    print(f"figure {counter[0]}/{counter[1]}: {name} ({os.path.getsize(path) // 1024} KB)",
          flush=True)


def fig1(runs, out, cnt, nums):
    orbit = runs["orbit"]
    th = np.radians(np.linspace(TH0, TH1, 400))
    arc = np.column_stack([R_ARC * np.cos(th), R_ARC * np.sin(th), np.full_like(th, Z0)])

    # Cross-check against the orbit scenario: the rows of its first pass over the arc.
    ang = np.degrees(np.unwrap(np.arctan2(orbit["y"], orbit["x"])))
    sel = np.flatnonzero((ang >= TH0 - 1e-9) & (ang <= TH1))
    dev = 0.0
    for i in sel:
        p = np.array([orbit["x"][i], orbit["y"][i], orbit["z"][i]])
        R = quat_to_R(orbit["qw"][i], orbit["qx"][i], orbit["qy"][i], orbit["qz"][i])
        dev = max(dev, np.abs(R - paper_frame(p)).max())
    r_sim = np.hypot(orbit["x"][sel], orbit["y"][sel])
    nums["fig1"] = dict(rows=len(sel), t_arc=float(orbit.t[sel[-1]]) if len(sel) else None,
                        max_frame_dev=dev, r_dev=float(np.abs(r_sim - R_ARC).max()),
                        z_dev=float(np.abs(orbit["z"][sel] - Z0).max()))

    fig = plt.figure(figsize=(9, 5.2))
    ax = fig.add_axes([-0.05, 0.0, 0.76, 0.96], projection="3d")
    ax.grid(True)
    ax.plot(arc[:, 0], arc[:, 1], arc[:, 2], color="k", lw=1.8,
            label="arc on z = z0 = 0.58, R = 0.9")
    # The arc's foot on z = 0, for depth.
    ax.plot(arc[:, 0], arc[:, 1], 0 * arc[:, 2], color="0.7", lw=0.8, ls="--",
            label="its projection on z = 0")
    ax.scatter([0], [0], [0], color="k", s=40, depthshade=False, label="target p* = 0")
    L = 0.22
    axis_labels = [r"$b_1 = -\hat p$", r"$b_2 = b_3 \times b_1$",
                   r"$b_3$ (up, in the vertical plane of $p$)"]
    for k, thd in enumerate(np.linspace(TH0, TH1, 7)):
        t = np.radians(thd)
        p = np.array([R_ARC * np.cos(t), R_ARC * np.sin(t), Z0])
        F = paper_frame(p)
        ax.plot([p[0], 0], [p[1], 0], [p[2], 0], color="0.6", lw=0.7, ls=":",
                label="line of sight" if k == 0 else None)
        for j, c in enumerate(("red", "green", "blue")):
            ax.quiver(*p, *(L * F[:, j]), color=c, lw=1.8, arrow_length_ratio=0.25,
                      label=axis_labels[j] if k == 0 else None)
        ax.text(*(p * np.array([1.12, 1.12, 1.0]) + np.array([0, 0, -0.10])), f"{thd:.0f}°",
                fontsize=7.5, color="0.3", ha="center")
    ax.set_xlim(-1.0, 1.0)
    ax.set_ylim(-0.1, 1.1)
    ax.set_zlim(0, 0.9)
    ax.set_box_aspect((2.0, 1.2, 0.9), zoom=1.08)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.view_init(elev=24, azim=-62)
    fig.suptitle("Fig. 1  pointing-altitude task geometry: arc θ ∈ [20°, 150°] on z = z0, "
                 "body axes every 21.7°", fontsize=10, y=0.97)
    fig.legend(*ax.get_legend_handles_labels(), loc="center left",
               bbox_to_anchor=(0.715, 0.58), framealpha=0.9)
    fig.text(0.725, 0.30, "frames: the paper's construction.\nsightline-sim orbit scenario, "
             f"{len(sel)} rows\non this arc: attitudes agree to {dev:.1e},\n"
             f"radius to {nums['fig1']['r_dev']:.1e} m, altitude exactly", fontsize=8,
             color="0.3", va="top")
    save(fig, out, "fig1_geometry.png", cnt)


# ---------------------------------------------------------------------------------- paper figs

def fig2(runs, out, cnt, nums):
    r = runs["orbit"]
    fl = 1e-18
    fig, ax = plt.subplots(figsize=(9, 5))
    ax.semilogy(r.t, floor_log(r["e_pt"], fl), color="tab:red",
                label=r"$e_{pt} = \|b_1 + \hat p\|$")
    zero = bool(np.all(r["e_z"] == 0))
    ax.semilogy(r.t, floor_log(r["e_z"], fl), color="tab:blue",
                label=r"$e_z = |e_3^\top p - z_0|$" + ("  (exactly 0 at every row: drawn at 1e-18)"
                                                       if zero else ""))
    ax.set_ylim(fl / 3, 1e-9)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("task error  [-] / [m]  (log)")
    ax.set_title(f"Fig. 2  scenario {r.scenario} (on-manifold start), law {r.law} "
                 f"({r.gain_text()}), pure invariance, corrected signs, dt = {r.dt:g} s")
    ax.legend(loc="center right")
    nums["fig2"] = dict(e_pt0=r["e_pt"][0], e_pt_max=r["e_pt"].max(), e_pt_end=r["e_pt"][-1],
                        e_z_max=r["e_z"].max(), T=r.t_end)
    fig.tight_layout()
    save(fig, out, "fig2_orbit_errors.png", cnt)


def kick_pair(runs):
    return [(runs["kick_k0"], C_K0, "k_z = 0"), (runs["kick_k5"], C_K5, "k_z = 5")]


def kick_title(fig_no, what, runs):
    r = runs["kick_k0"]
    return (f"Fig. {fig_no}  {what}: scenario {r.scenario} (+0.2 m/s), law {r.law} (paper), "
            "k_z = 0 vs 5, k_yaw = k_pitch = 0")


def fig3(runs, out, cnt, nums):
    fig, ax = plt.subplots(figsize=(9, 5))
    for r, c, lab in kick_pair(runs):
        ax.plot(r.t, r["e_z"], color=c, label=r.label(lab))
        mark_end(ax, r, r["e_z"], c)
    k5 = runs["kick_k5"]
    ax.axhline(0.04, color=C_K5, ls="--", lw=0.8)
    ax.text(1.0, 0.045, r"$\mu_z(0)/k_z$ = 0.04 m", color=C_K5, fontsize=8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(r"$e_z = |e_3^\top p - z_0|$ [m]")
    ax.set_title(kick_title(3, "altitude error", runs))
    ax.legend(loc="upper left")
    ax.text(0.30, 0.22, "runs end where |e3'b3| < 0.05 (x): the roll about b1 is free\n"
            "(tau1 = 0) and its zero dynamics are unstable", transform=ax.transAxes,
            ha="left", fontsize=8, color="0.3")
    ax.set_xlim(0, max(r.t_end for r, _, _ in kick_pair(runs)) * 1.05)
    fig.tight_layout()
    save(fig, out, "fig3_kick_ez.png", cnt)
    for r, _, lab in kick_pair(runs):
        nums[f"kick {lab}"] = dict(T=r.t_end, rc=r.rc, err=r.err, e_z_end=r["e_z"][-1],
                                   mu_z_end=r["mu_z"][-1], s3_end=r["s3"][-1],
                                   rho_min=r["rho"].min(), f_max=r["f"].max(),
                                   e_pt_max=r["e_pt"].max(),
                                   tau2=(r["tau2"].min(), r["tau2"].max()),
                                   tau3=(r["tau3"].min(), r["tau3"].max()),
                                   t_s3_below_0p5=first_time(r.t, np.abs(r["s3"]) < 0.5))
    nums["kick k_z = 5"]["e_z_at_1s"] = float(np.interp(1.0, k5.t, k5["e_z"]))


def fig4(runs, out, cnt, nums):
    fig, ax = plt.subplots(figsize=(9, 5))
    fl = 1e-18
    for r, c, lab in kick_pair(runs):
        y = floor_log(r["mu_z"], fl)
        ax.semilogy(r.t, y, color=c, label=r.label(lab))
        mark_end(ax, r, y, c)
    k5 = runs["kick_k5"]
    ax.semilogy(k5.t, 0.2 * np.exp(-5 * k5.t), color="k", ls="--", lw=0.8,
                label=r"$0.2\,e^{-5t}$ (the proposition's $\mu_z(0)e^{-k_z t}$)")
    ax.set_xlabel("t [s]")
    ax.set_ylabel(r"$|\mu_z| = |e_3^\top v|$ [m/s]  (log)")
    ax.set_title(kick_title(4, "vertical residual", runs))
    ax.legend(loc="lower left")
    ax.set_xlim(0, k5.t_end * 1.05)
    fig.tight_layout()
    save(fig, out, "fig4_kick_muz.png", cnt)


def fig5(runs, out, cnt, nums):
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 5.2), sharex=True)
    for r, c, lab in kick_pair(runs):
        for a in (a1, a2):
            a.plot(r.t, r["f"], color=c, label=r.label(lab))
            mark_end(a, r, r["f"], c)
    a1.set_ylabel("f [N]")
    a1.set_title(kick_title(5, "thrust", runs))
    a1.legend(loc="upper left")
    a1.text(0.35, 0.55, "f = m (g - k_z mu_z) / (e3'b3) grows without bound as b3 tips horizontal",
            transform=a1.transAxes, ha="center", fontsize=8, color="0.3")
    a2.set_ylim(9.5, 13.5)
    a2.set_ylabel("f [N]  (zoom)")
    a2.set_xlabel("t [s]")
    a2.axhline(11.659, color="0.5", lw=0.7, ls="--")
    a2.text(0.02, 11.75, "on the orbit: f = m g / (e3'b3) = 11.66 N", fontsize=8, color="0.3")
    a2.set_xlim(0, runs["kick_k5"].t_end * 1.05)
    fig.tight_layout()
    save(fig, out, "fig5_kick_thrust.png", cnt)


def regularity(axes, runs_colors, title, label_x):
    a1, a2 = axes
    for r, c, lab in runs_colors:
        s = np.abs(r["s3"])
        a1.plot(r.t, s, color=c, label=r.label(lab), **ref_style(r, runs_colors))
        mark_end(a1, r, s, c)
        a2.plot(r.t, r["rho"], color=c, label=r.label(lab), **ref_style(r, runs_colors))
        mark_end(a2, r, r["rho"], c)
    for a, th, name in ((a1, MIN_S3, "min |e3'b3|"), (a2, MIN_RHO, "min rho")):
        a.axhline(th, color="k", ls="--", lw=1.0)
        a.text(label_x, th, f"threshold: {name} = {th:g}", transform=a.get_yaxis_transform(),
               ha="center", va="bottom", fontsize=8)
    a1.set_ylim(0, 1.0)
    a2.set_ylim(0, max(r["rho"].max() for r, _, _ in runs_colors) * 1.12)
    a1.set_ylabel(r"$|e_3^\top b_3|$ [-]")
    a2.set_ylabel(r"$\rho = \|p - p_\star\|$ [m]")
    a2.set_xlabel("t [s]")
    a1.set_title(title)


def fig6(runs, out, cnt, nums):
    fig, axes = plt.subplots(2, 1, figsize=(9, 5.4), sharex=True)
    regularity(axes, kick_pair(runs), kick_title(6, "regularity monitors", runs), 0.6)
    axes[0].legend(loc="lower left")
    axes[1].set_xlim(0, runs["kick_k5"].t_end * 1.05)
    fig.tight_layout()
    save(fig, out, "fig6_kick_regularity.png", cnt)


def fig7(runs, out, cnt, nums):
    r = runs["kick_k5"]
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 5.2), sharex=True)
    for a, col, c in ((a1, "tau2", "tab:red"), (a2, "tau3", "tab:blue")):
        a.plot(r.t, r[col], color=c, label=r.label(fr"$\{col}$ (corrected law)"))
        mark_end(a, r, r[col], c)
        a.axhline(0, color="0.5", lw=0.6)
        a.legend(loc="upper left" if col == "tau2" else "lower left")
    a1.set_ylabel(r"$\tau_2$ [N m]")
    a2.set_ylabel(r"$\tau_3$ [N m]")
    a2.set_xlabel("t [s]")
    a1.set_title(f"Fig. 7  torques: scenario {r.scenario}, law {r.law} ({r.gain_text()}), "
                 "corrected signs, tau1 = 0")
    a2.set_xlim(0, r.t_end * 1.05)
    fig.tight_layout()
    save(fig, out, "fig7_kick_torques.png", cnt)


# ---------------------------------------------------------------------------------- the laws

def kick_laws(runs):
    return [(runs["kick_k5"], C_REF, "vnhc, paper law (k_z=5, k_yaw=k_pitch=0)"),
            (runs["kick_level"], C_LEVEL, None), (runs["kick_attract"], C_ATTRACT, None)]


def ref_style(r, runs_colors):
    """The paper's law, when drawn beside the other laws: dashed on top (it can coincide)."""
    if len(runs_colors) == 3 and r is runs_colors[0][0] and runs_colors[0][1] == C_REF:
        return dict(ls="--", zorder=3)
    return {}


def laws_title(fig_no, what, scenario):
    return f"Fig. {fig_no} under the laws: {what}, scenario {scenario}, default gains of each law"


def fig2_laws(runs, out, cnt, nums):
    rs = [(runs["orbit20_vnhc"], C_REF, "vnhc, paper law (k=0)"),
          (runs["orbit20_level"], C_LEVEL, None), (runs["orbit20_attract"], C_ATTRACT, None)]
    fl = 1e-18
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 5.4), sharex=True)
    for r, c, lab in rs:
        a1.semilogy(r.t, floor_log(r["e_pt"], fl), color=c, **ref_style(r, rs),
                    label=r.label(lab))
        a2.plot(r.t, np.abs(r["s3"]), color=c, **ref_style(r, rs), label=r.label(lab))
    a1.set_ylim(1e-17, 1e-9)
    a2.set_xlim(0, 20)
    a1.set_ylabel(r"$e_{pt}$ [-]  (log)")
    ez = max(r["e_z"].max() for r, _, _ in rs)
    a1.set_title(laws_title(2, "pointing error and zero dynamics", "orbit (on-manifold start)")
                 + ("\ne_z = 0 exactly at every row of all three runs" if ez == 0 else
                    f"\nmax e_z = {ez:.1e} m"))
    a1.legend(loc="lower right")
    a2.axhline(MIN_S3, color="k", ls="--", lw=1.0)
    a2.text(0.995, MIN_S3, f"min |e3'b3| = {MIN_S3:g}", transform=a2.get_yaxis_transform(),
            ha="right", va="bottom", fontsize=8)
    a2.set_ylim(0, 1.0)
    a2.set_ylabel(r"$|e_3^\top b_3|$ [-]")
    a2.set_xlabel("t [s]")
    v = runs["orbit20_vnhc"]
    t_dep = first_time(v.t, np.abs(np.abs(v["s3"]) - np.abs(v["s3"][0])) > 1e-3)
    a2.text(0.02, 0.15, "vnhc: the roll about b1 (tau1 = 0) drifts off the orbit's value "
            f"from t ≈ {t_dep:.1f} s" if t_dep else "", transform=a2.transAxes, fontsize=8,
            color="0.3")
    fig.tight_layout()
    save(fig, out, "fig2_laws_orbit.png", cnt)
    nums["orbit 20 s"] = {r.law: dict(e_pt_max=r["e_pt"].max(), e_z_max=r["e_z"].max(),
                                      s3_min=np.abs(r["s3"]).min(), rc=r.rc) for r, _, _ in rs}
    nums["orbit 20 s"]["vnhc s3 departs (>1e-3) at"] = t_dep


def fig3_laws(runs, out, cnt, nums):
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 5.4), sharex=True)
    rs = kick_laws(runs)
    for r, c, lab in rs:
        a1.plot(r.t, r["e_z"], color=c, **ref_style(r, rs), label=r.label(lab))
        mark_end(a1, r, r["e_z"], c)
        y = floor_log(r["e_z"], 1e-18)
        a2.semilogy(r.t, y, color=c, **ref_style(r, rs))
        mark_end(a2, r, y, c)
    a1.axhline(0.04, color=C_LEVEL, ls="--", lw=0.8)
    a1.text(19.9, 0.0385, r"$\mu_z(0)/k_z$ = 0.04 m", color=C_LEVEL, fontsize=8, ha="right",
            va="top")
    a1.set_ylabel(r"$e_z$ [m]")
    a2.set_ylabel(r"$e_z$ [m]  (log)")
    a2.set_ylim(1e-16, 1)
    a2.set_xlabel("t [s]")
    a1.set_title(laws_title(3, "altitude error", "vertical-kick (+0.2 m/s)"))
    a1.legend(loc="center right")
    a1.set_xlim(0, 20)
    fig.tight_layout()
    save(fig, out, "fig3_laws_kick_ez.png", cnt)
    L, A = runs["kick_level"], runs["kick_attract"]
    ia = int(np.argmax(A["e_z"]))
    nums["kick laws"] = dict(
        level_e_z_end=L["e_z"][-1], level_e_z_at_2s=float(np.interp(2.0, L.t, L["e_z"])),
        level_s3_min=np.abs(L["s3"]).min(), level_rho_min=L["rho"].min(),
        attract_e_z_peak=A["e_z"][ia], attract_t_peak=A.t[ia], attract_e_z_end=A["e_z"][-1],
        attract_settle_1e6=settle_time(A.t, A["e_z"], 1e-6),
        attract_settle_1e3=settle_time(A.t, A["e_z"], 1e-3),
        attract_s3_min=np.abs(A["s3"]).min(), attract_rho_min=A["rho"].min(),
        level_mu_z_1e12=settle_time(L.t, L["mu_z"], 1e-12),
        level_e_pt_max=L["e_pt"].max(), attract_e_pt_max=A["e_pt"].max(),
        level_f=(L["f"].min(), L["f"].max()), attract_f=(A["f"].min(), A["f"].max()),
        level_tau={k: (L[k].min(), L[k].max()) for k in ("tau1", "tau2", "tau3")},
        attract_tau={k: (A[k].min(), A[k].max()) for k in ("tau1", "tau2", "tau3")},
        level_rho_after_5s=(L["rho"][L.t > 5].min(), L["rho"][L.t > 5].max(),
                            period(L.t, L["rho"])),
        attract_rho_after_5s=(A["rho"][A.t > 5].min(), A["rho"][A.t > 5].max(),
                              period(A.t, A["rho"])))


def fig4_laws(runs, out, cnt, nums):
    fig, ax = plt.subplots(figsize=(9, 5))
    fl = 1e-18
    rs = kick_laws(runs)
    for r, c, lab in rs:
        y = floor_log(r["mu_z"], fl)
        ax.semilogy(r.t, y, color=c, **ref_style(r, rs), label=r.label(lab))
        mark_end(ax, r, y, c)
    ax.set_ylim(fl / 3, 1)
    ax.set_xlim(0, 20)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(r"$|\mu_z| = |e_3^\top v|$ [m/s]  (log; exact 0 drawn at 1e-18)")
    ax.set_title(laws_title(4, "vertical velocity residual", "vertical-kick (+0.2 m/s)"))
    ax.legend(loc="upper right")
    fig.tight_layout()
    save(fig, out, "fig4_laws_kick_muz.png", cnt)


def fig5_laws(runs, out, cnt, nums):
    fig, ax = plt.subplots(figsize=(9, 5))
    for r, c, lab in kick_laws(runs)[1:]:
        ax.plot(r.t, r["f"], color=c, label=r.label(lab))
    ax.axhline(11.659, color="0.5", lw=0.7, ls="--")
    ax.text(19.9, 11.62, "on the orbit: f = m g / (e3'b3) = 11.66 N", fontsize=8, color="0.3",
            ha="right", va="top")
    ax.set_xlim(0, 20)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("f [N]")
    ax.set_title(laws_title(5, "thrust", "vertical-kick (+0.2 m/s)")
                 + "\n(vnhc, the paper's law, is in Fig. 5: it reaches 200 N before it leaves "
                   "the regular set)")
    ax.legend(loc="lower right")
    fig.tight_layout()
    save(fig, out, "fig5_laws_kick_thrust.png", cnt)


def fig6_laws(runs, out, cnt, nums):
    fig, axes = plt.subplots(2, 1, figsize=(9, 5.4), sharex=True)
    regularity(axes, kick_laws(runs), laws_title(6, "regularity monitors",
                                                 "vertical-kick (+0.2 m/s)"), 0.6)
    axes[0].legend(loc="center right")
    axes[1].set_xlim(0, 20)
    fig.tight_layout()
    save(fig, out, "fig6_laws_kick_regularity.png", cnt)


def fig7_laws(runs, out, cnt, nums):
    rs = kick_laws(runs)[1:]
    fig, axes = plt.subplots(3, 1, figsize=(9, 5.6), sharex=True)
    for a, col in zip(axes, ("tau1", "tau2", "tau3")):
        for r, c, lab in rs:
            a.plot(r.t, r[col], color=c, lw=1.2, label=r.label(lab))
        if col != "tau2":
            a.axhline(0, color="0.5", lw=0.6)
        a.set_ylabel(fr"$\{col}$ [N m]")
    axes[0].set_title(laws_title(7, "torques", "vertical-kick (+0.2 m/s)")
                      + "\n(both hold the horizon level through tau1; vnhc, the paper's law, "
                        "has tau1 = 0 and is in Fig. 7)")
    axes[0].legend(loc="upper right", fontsize=8, ncol=2)
    axes[0].set_ylim(-1.1, 1.4)
    axes[-1].set_xlabel("t [s]")
    axes[-1].set_xlim(0, 20)
    fig.tight_layout()
    save(fig, out, "fig7_laws_kick_torques.png", cnt)


def fig8(runs, out, cnt, nums):
    rs = [(runs["yaw_vnhc"], C_REF, "vnhc, paper law (k=0)"),
          (runs["yaw_level"], C_LEVEL, None), (runs["yaw_attract"], C_ATTRACT, None)]
    fl = 1e-18
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 5.4), sharex=True)
    for a, col, ylab in ((a1, "e_pt", r"$e_{pt} = \|b_1 + \hat p\|$ [-]  (log)"),
                         (a2, "e_z", r"$e_z$ [m]  (log)")):
        for r, c, lab in rs:
            y = floor_log(r[col], fl)
            a.semilogy(r.t, y, color=c, **ref_style(r, rs), label=r.label(lab))
            mark_end(a, r, y, c)
        a.axhline(1e-6, color="k", ls="--", lw=0.8)
        a.set_ylim(1e-16, 1)
        a.set_ylabel(ylab)
    a1.text(19.9, 1.4e-6, "1e-6", ha="right", fontsize=8)
    a1.set_title("Fig. 8  configuration errors: scenario yaw-offset (b1 10° off the line of "
                 "sight, 0.1 m above z0),\ndefault gains of each law")
    a2.legend(loc="center right")
    a2.set_xlabel("t [s]")
    a2.set_xlim(0, 20)
    fig.tight_layout()
    save(fig, out, "fig8_yaw_offset.png", cnt)
    A, L, V = runs["yaw_attract"], runs["yaw_level"], runs["yaw_vnhc"]
    nums["yaw-offset"] = dict(
        e_pt0=A["e_pt"][0], e_z0=A["e_z"][0],
        attract_e_pt_1e6=settle_time(A.t, A["e_pt"], 1e-6),
        attract_e_z_1e6=settle_time(A.t, A["e_z"], 1e-6),
        attract_end=(A["e_pt"][-1], A["e_z"][-1]), attract_s3_min=np.abs(A["s3"]).min(),
        level_end=(L["e_pt"][-1], L["e_z"][-1]),
        level_e_pt_range=(L["e_pt"].min(), L["e_pt"].max()), level_rc=L.rc,
        vnhc_T=V.t_end, vnhc_rc=V.rc, vnhc_err=V.err)


def readme_wind(t, scale=1.0):
    """The force of scenarios/wind.yaml (times scale) at times t: (x, y, z) rows."""
    return np.stack([np.full_like(t, 0.3 * scale), 0.2 * scale * np.sin(2 * np.pi * t / 4.0),
                     np.zeros_like(t)], axis=1)


def radius(r):
    return np.hypot(r["x"], r["y"])


def fig9(runs, out, cnt, nums):
    rs = [(runs["wind_level"], C_LEVEL, None), (runs["wind_attract"], C_ATTRACT, None),
          (runs["wind_lee"], C_LEE, None), (runs["wind_station"], C_STATION, None)]
    fig = plt.figure(figsize=(9, 7.2))
    a1 = fig.add_subplot(3, 1, 1)
    a2 = fig.add_subplot(3, 1, 2, sharex=a1)
    a3 = fig.add_subplot(3, 1, 3)
    for r, c, lab in rs:
        m = r.t <= 120
        y = floor_log(r["e_pt"][m], 1e-18)
        a1.semilogy(r.t[m], y, color=c, lw=1.1, label=r.label(r.law))
        mark_end(a1, r, y, c)
        a2.semilogy(r.t[m], radius(r)[m], color=c, lw=1.1)
    a1.axhline(1e-6, color="k", ls="--", lw=0.8)
    a1.set_ylim(1e-12, 1)
    a1.set_ylabel(r"$e_{pt}$ [-]  (log)")
    a1.set_title("Fig. 9  the README's wind (0.3 N along x + 0.2 N gust along y, 4 s): no law sees it; "
                 "vnhc-station estimates it")
    a1.legend(loc="lower left", fontsize=7.5, ncol=2)
    a2.axhspan(0.85, 0.95, color=C_STATION, alpha=0.12, lw=0)
    a2.set_ylabel("horizontal radius [m]  (log)")
    a2.set_xlabel("t [s]")
    a2.set_xlim(0, 120)
    S = runs["wind_station"]
    m = S.t <= 12
    w = readme_wind(S.t[m])
    for i, (ax_name, col) in enumerate((("x", "tab:red"), ("y", "tab:green"))):
        a3.plot(S.t[m], w[:, i], color=col, lw=3.0, alpha=0.3, label=f"true wind {ax_name}")
        a3.plot(S.t[m], S[f"wind_est_{ax_name}"][m], color=col, lw=1.0, label=f"vnhc-station estimate {ax_name}")
    a3.set_xlim(0, 12)
    a3.set_xlabel("t [s]")
    a3.set_ylabel("force [N]")
    a3.legend(loc="lower right", fontsize=7.5, ncol=2)
    fig.tight_layout()
    save(fig, out, "fig9_wind_laws.png", cnt)
    nums["wind"] = {r.law: dict(e_pt_max_after_5s=r["e_pt"][r.t > 5].max(), radius=(radius(r).min(), radius(r).max()),
                               t_end=r.t_end, rc=r.rc) for r, _, _ in rs}


def fig10(runs, out, cnt, nums):
    cases = [(runs["wind_station"], "tab:red", "README wind", 1.0),
             (runs["wind2_station"], "tab:orange", "twice that wind", 2.0),
             (runs["kick_station"], "tab:blue", "vertical kick, no wind", 0.0),
             (runs["orbit_station"], "0.3", "orbit, no wind", 0.0)]
    fig, (a1, a2, a3) = plt.subplots(3, 1, figsize=(9, 7.2), sharex=True)
    for r, c, lab, scale in cases:
        a1.semilogy(r.t, floor_log(r["e_pt"], 1e-18), color=c, lw=1.0, label=lab)
        a2.plot(r.t, radius(r), color=c, lw=1.0, label=lab)
        est = np.stack([r["wind_est_x"], r["wind_est_y"], r["wind_est_z"]], axis=1)
        err = np.linalg.norm(est - readme_wind(r.t, scale), axis=1)
        if scale > 0:
            a3.semilogy(r.t, floor_log(err, 1e-18), color=c, lw=1.0, label=lab)
    a1.axhline(1e-6, color="k", ls="--", lw=0.8)
    a1.text(59.5, 1.5e-6, "goal after 5 s: 1e-6", ha="right", fontsize=8)
    a1.set_ylim(1e-16, 1)
    a1.set_ylabel(r"$e_{pt}$ [-]  (log)")
    a1.set_title("Fig. 10  vnhc-station with its defaults, dt = 1 ms: pointing, orbit radius and the force "
                 "estimate's error\n(the first 60 s of 600 s runs; the rest repeats, see the numbers in laws.md)")
    a1.legend(loc="upper right", fontsize=7.5, ncol=2)
    a2.axhspan(0.85, 0.95, color="tab:red", alpha=0.08, lw=0)
    a2.axhline(0.9, color="k", lw=0.6)
    a2.set_ylim(0.85, 0.95)
    a2.set_ylabel("horizontal radius [m]")
    a3.set_ylabel(r"$|\hat w - w|$ [N]  (log)")
    a3.set_ylim(1e-12, 10)
    a3.legend(loc="upper right", fontsize=7.5)
    a3.set_xlabel("t [s]")
    a3.set_xlim(0, 60)
    fig.tight_layout()
    save(fig, out, "fig10_station_cases.png", cnt)
    nums["vnhc-station"] = {lab: dict(e_pt_after_5s=r["e_pt"][r.t > 5].max(), e_z_after_5s=r["e_z"][r.t > 5].max(),
                                      radius=(radius(r).min(), radius(r).max()),
                                      radius_after_30s=(radius(r)[r.t > 30].min(), radius(r)[r.t > 30].max()),
                                      peak_tau=np.sqrt(r["tau1"]**2 + r["tau2"]**2 + r["tau3"]**2).max())
                            for r, _, lab, _ in cases}


TRADE_NOISE = ["0", "0.001", "0.01"]
TRADE_BW = [5, 10, 20, 40, 80]
MASS_LAWS = ["vnhc_level", "vnhc_attract", "lee_se3", "vnhc_station"]


def fig11(runs, out, cnt, nums):
    """vnhc-station's observer bandwidth against velocity noise, in the README's wind."""
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.8))
    colors = {"0": "0.3", "0.001": "tab:blue", "0.01": "tab:red"}
    table = {}
    for noise in TRADE_NOISE:
        pt, z = [], []
        for bw in TRADE_BW:
            r = runs[f"trade_{noise}_{bw}"]
            m = r.t >= 10
            est = np.stack([r["wind_est_x"], r["wind_est_y"], r["wind_est_z"]], axis=1)[m]
            err = np.linalg.norm(est - readme_wind(r.t[m]), axis=1)
            pt.append(np.sqrt(np.mean(r["e_pt"][m] ** 2)) if r.rc == 0 else np.nan)
            z.append(np.sqrt(np.mean(err ** 2)) if r.rc == 0 else np.nan)
        lab = "no noise" if noise == "0" else f"velocity noise {noise} m/s"
        a1.loglog(TRADE_BW, np.maximum(pt, 1e-16), "o-", color=colors[noise], label=lab)
        a2.loglog(TRADE_BW, np.maximum(z, 1e-16), "o-", color=colors[noise], label=lab)
        table[lab] = {f"bw {bw}": (p_, z_) for bw, p_, z_ in zip(TRADE_BW, pt, z)}
    for a, what in ((a1, r"rms $e_{pt}$ [-]"), (a2, r"rms $|\hat w - w|$ [N]")):
        a.set_xlabel("observer_bandwidth [1/s]")
        a.set_ylabel(what + ", t = 10-30 s")
        a.set_xticks(TRADE_BW)
        a.set_xticklabels([str(b) for b in TRADE_BW])
        a.axvline(40, color="k", ls=":", lw=0.8)
    a1.legend(loc="upper right", fontsize=7.5)
    fig.suptitle("Fig. 11  vnhc-station in the README's wind, the law seeing a noisy velocity. Right: a slow observer "
                 "lags the gust, a fast one passes the noise\non (default 40, dotted). Left: the pointing error is set "
                 "by the noise the inner loop sees directly, not by the estimate's", x=0.01, ha="left", fontsize=9)
    fig.tight_layout()
    save(fig, out, "fig11_noise_vs_observer.png", cnt)
    nums["noise vs observer bandwidth (rms e_pt, rms force estimate error [N])"] = table


def fig12(runs, out, cnt, nums):
    """A real vehicle: the Crazyflie's rotors at their limit; each law with a 10 % mass error."""
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 6.4))
    r = runs["cf_fall"]
    t_max = 2.3e-8 * 2500.0 ** 2
    sat = r["saturated"] > 0
    for i, c in enumerate(("tab:orange", "tab:blue", "tab:pink", "tab:green")):
        a1.plot(r.t, r[f"rotor{i + 1}"], color=c, lw=1.1, label=f"rotor {i + 1}")
    a1.axhline(t_max, color="tab:red", ls="--", lw=0.9)
    a1.axhline(0.03 * 9.8 / 4, color="k", ls=":", lw=0.8)
    a1.text(2.95, t_max * 1.02, "limit 0.144 N (2500 rad/s)", ha="right", va="bottom", fontsize=8)
    a1.text(2.95, 0.03 * 9.8 / 4 * 0.9, "hover m g / 4", ha="right", va="top", fontsize=8)
    a1.fill_between(r.t, 0, t_max * 1.1, where=sat, color="tab:red", alpha=0.12, lw=0,
                    label="command beyond the rotors")
    a1.set_xlim(0, 3)
    a1.set_ylim(0, t_max * 1.15)
    a1.set_ylabel("rotor thrust [N]")
    a1.set_xlabel("t [s]")
    a1.legend(loc="lower right", fontsize=7.5, ncol=5)
    a1.set_title("Fig. 12  top: the Crazyflie preset falling at 3 m/s under lee-se3 (the allocation clips the command; "
                 "the motors,\n72 ms behind, follow it); bottom: the vertical kick, the law believing the mass 10 % high",
                 loc="left", fontsize=9)
    colors = {"vnhc_level": C_LEVEL, "vnhc_attract": C_ATTRACT, "lee_se3": C_LEE, "vnhc_station": C_STATION}
    late = {}
    for name in MASS_LAWS:
        m = runs[f"mass_{name}"]
        a2.semilogy(m.t, floor_log(m["e_z"], 1e-16), color=colors[name], lw=1.1, label=m.law)
        late[m.law] = m["e_z"][m.t >= 15].max()
    a2.axhline(1e-4, color="k", ls="--", lw=0.8)
    a2.text(29.5, 1.3e-4, "1e-4", ha="right", fontsize=8)
    a2.set_ylim(1e-16, 10)
    a2.set_xlim(0, 30)
    a2.set_ylabel(r"$e_z$ [m]  (log)")
    a2.set_xlabel("t [s]")
    a2.legend(loc="lower left", fontsize=7.5, ncol=4)
    fig.tight_layout()
    save(fig, out, "fig12_real_vehicle.png", cnt)
    nums["crazyflie fall"] = {"saturated_s": sat.sum() * (r.t[1] - r.t[0]), "rotor_max": max(r[f"rotor{i}"].max() for i in range(1, 5))}
    nums["10 % mass error, max e_z after 15 s"] = late


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    csv_dir, out = sys.argv[1], sys.argv[2]
    names = ["orbit", "kick_k0", "kick_k5", "kick_level", "kick_attract", "orbit20_vnhc",
             "orbit20_level", "orbit20_attract", "yaw_vnhc", "yaw_level", "yaw_attract",
             "wind_level", "wind_attract", "wind_lee", "wind_station", "wind2_station", "kick_station",
             "orbit_station", "cf_fall"] + [f"mass_{n}" for n in MASS_LAWS] + \
            [f"trade_{n}_{b}" for n in TRADE_NOISE for b in TRADE_BW]
    runs = {n: Run(csv_dir, n) for n in names}
    figs = [fig1, fig2, fig3, fig4, fig5, fig6, fig7,
            fig2_laws, fig3_laws, fig4_laws, fig5_laws, fig6_laws, fig7_laws, fig8, fig9, fig10, fig11, fig12]
    cnt = [0, len(figs)]
    nums = {}
    os.makedirs(out, exist_ok=True)
    for f in figs:
        f(runs, out, cnt, nums)
    print("numbers (quoted in docs/figures.md):")
    for k, v in nums.items():
        print(f"  {k}:")
        for kk, vv in v.items():
            print(f"    {kk}: {pretty(vv)}")


def pretty(v):
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k}: {pretty(x)}" for k, x in v.items()) + "}"
    if isinstance(v, tuple):
        return "(" + ", ".join(pretty(x) for x in v) + ")"
    if isinstance(v, (float, np.floating)):
        return f"{float(v):.4g}"
    return str(v)


if __name__ == "__main__":
    main()
