# %% [markdown]
# # Φ1 from a DataFrame to `traj.c`
#
# A notebook-style walk through eqln from Python (open it in Jupyter or VS Code as cells, or
# run it with `python3 examples/phi1_notebook.py`): fit the paper's Φ1 skill (§4.1, a reach over
# an obstacle of variable height γ₁) from its demonstrations, read the equation, check it, and
# export it for a robot controller.

# %%
import eqln

demos = eqln.dataset("phi1")  # a pandas DataFrame: demo, g1, s, x, y, z
demos.head()

# %% [markdown]
# Fit on the demonstrations inside the training box (the others are held back), with the
# workspace penalty of the paper. `task_spec` holds these arguments for a built-in task; for
# your own data, write them out: `params=["g1"], time="s", outputs=["x", "y", "z"], ...`.

# %%
spec = eqln.task_spec("phi1")
model = eqln.fit(demos, **spec, seed=0)
model  # a notebook shows the equations typeset

# %%
print(model.equations(digits=3))

# %% [markdown]
# How far outside the demonstrations does it hold? Compare with a held-back demonstration,
# and ask for a guaranteed enclosure of every output over the feature box.

# %%
far = demos[demos["g1"] > spec["train_box"]["g1"][1]]
error = model.predict(far["g1"].to_numpy(), far["s"].to_numpy()) - far[["x", "y", "z"]].to_numpy()
print(f"extrapolation MSE: {(error ** 2).mean():.2e}")
print(model.bounds())

# %% [markdown]
# Export dependency-free C for the controller (`traj.c` and `traj.h`), proven equal to the
# model: `void traj(const double gamma[1], double t, double out[3])`.

# %%
print(model.export("c", path="traj.c"))
model.save("phi1.json")
