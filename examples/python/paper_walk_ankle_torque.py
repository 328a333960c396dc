"""The paper's walk from Python: run it, look at the summary, plot both ankle torques.

Notebook-style: each "# %%" starts a cell (VS Code, Spyder, Jupyter's jupytext read them); run
the whole file with
    PYTHONPATH=build/src/python /usr/bin/python3 \
        examples/python/paper_walk_ankle_torque.py [OUT.png]
It writes OUT.png (default: paper_walk_ankle_torque.png in the working folder).
"""
# %% Imports. The Agg backend draws to files (no display needed).
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import bipedsim  # noqa: E402

EXAMPLES = pathlib.Path(__file__).resolve().parents[1]
png = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "paper_walk_ankle_torque.png")

# %% Run the paper's walk (examples/scenarios/paper_walk.yaml) as `bipedsim run` would.
# Overrides go in set=, e.g. set={"servos.joints.ankle_r.gains.kp": 300}.
r = bipedsim.run(EXAMPLES / "scenarios" / "paper_walk.yaml")
s = r.summary
walk = s["walk"]
print(f"{s['scenario']}: completed {s['completed']}, fell {s['fell']}, {s['rows']} samples, "
      f"{s['wall_time_s']:.2f} s wall")
print(f"walk: {walk['steps']} steps, {walk['distance_m']:.3f} m, "
      f"{walk['mean_speed_mps']:.3f} m/s")
first = walk["first_step"]
print(f"first step: {first['ankle_joint']} peak torque {first['ankle_r_peak_torque_Nm']:.1f} N*m "
      "(5 ms average; paper: 80 N*m)")

# %% The log is a dict of NumPy arrays, one per log.csv column.
t = r.log["time_s"]
ankle_l = r.log["ankle_l_torque_Nm"]
ankle_r = r.log["ankle_r_torque_Nm"]
print(f"peak |ankle torque|: left {abs(ankle_l).max():.1f} N*m, right {abs(ankle_r).max():.1f} N*m "
      "(single samples, touchdown spikes included)")

# %% Plot both ankles, the swing phases shaded (a foot's contact signal off).
fig, ax = plt.subplots(figsize=(10, 4.5))
ax.plot(t, ankle_l, lw=0.8, label="ankle_l")
ax.plot(t, ankle_r, lw=0.8, label="ankle_r")
for foot, colour in (("foot_l", "C0"), ("foot_r", "C1")):
    ax.fill_between(t, 0, 1, where=r.log[f"{foot}_signal"] < 0.5, color=colour, alpha=0.08,
                    transform=ax.get_xaxis_transform(), label=f"{foot} swinging")
# The touchdown spikes reach hundreds of N*m for a sample; the plot shows the walking range.
ax.set_ylim(-150, 150)
ax.set_xlabel("time (s)")
ax.set_ylabel("ankle torque (N*m)")
ax.set_title(f"The paper's walk: {walk['steps']} steps, {walk['distance_m']:.2f} m")
ax.grid(alpha=0.3)
ax.legend(loc="upper left", ncol=4, fontsize="small")
fig.tight_layout()
fig.savefig(png, dpi=120)
print(f"wrote {png}")
