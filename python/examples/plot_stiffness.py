"""The mount's dynamic stiffness from Python: |K| and loss angle of the
original mount and of the paper's optimum (Table I, model No. 3's G) at two
displacement amplitudes, plotted with matplotlib (docs/python.md).

    python plot_stiffness.py --out stiffness.png
"""

from __future__ import annotations

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import hemopt  # noqa: E402

PAPER_OPTIMUM = [0.51, 1.41, 0.68, 0.91, 0.72]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="stiffness.png")
    a = ap.parse_args()

    original = hemopt.Config.default()
    # A design's ratios scale the [hem] values of its variables.
    names = [v["name"] for v in original.design_variables()]
    optimum = original.with_hem(**{n: r * original[n] for n, r in zip(names, PAPER_OPTIMUM)})

    f = hemopt.log_frequencies(1.0, 50.0, 120)  # Hz
    fig, (ax_k, ax_l) = plt.subplots(2, 1, sharex=True, figsize=(7, 6), constrained_layout=True)
    for label, cfg, color in (("original", original, "tab:blue"), ("optimum G", optimum, "tab:red")):
        for amplitude_m, style in ((0.1e-3, "--"), (1e-3, "-")):
            k, loss = hemopt.dynamic_stiffness(cfg, f, amplitude_m)
            name = f"{label}, {1e3 * amplitude_m:g} mm"
            ax_k.plot(f, k / 1e3, style, color=color, label=name)
            ax_l.plot(f, loss, style, color=color, label=name)
    ax_k.set_xscale("log")
    ax_k.set_xticks([1, 2, 5, 10, 20, 50], ["1", "2", "5", "10", "20", "50"])
    ax_k.set_ylabel("|K| (kN/m)")
    ax_l.set_ylabel("loss angle (°)")
    ax_l.set_xlabel("frequency (Hz)")
    for ax in (ax_k, ax_l):
        ax.grid(True, which="both", alpha=0.3)
    ax_k.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")
    fig.suptitle("Dynamic stiffness of the mount (hemopt.dynamic_stiffness)")
    fig.savefig(a.out, dpi=110)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
