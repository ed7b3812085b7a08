"""Opening delay against oil viscosity, from Python (notebook style).

    pip install ./python            # from the repository root
    python examples/python/viscosity_study.py

Prints the delay for each viscosity and, if matplotlib is installed, draws
it with the no-film reference and saves viscosity_study.png.
"""

import stiction

viscosities = [50, 100, 200, 300, 400, 600, 800, 1000]  # cSt
rows = stiction.sweep({"film.viscosity_cst": viscosities})
no_film = stiction.run(set={"film.viscosity_cst": 0, "run.output": "none"}).summary

print(f"{'cSt':>6} {'delay (deg)':>12} {'eta_v':>8} {'suction loss (J)':>17}")
for r in rows:
    print(
        f"{r['film.viscosity_cst']:>6} {r['delay_deg']:>12.3f} "
        f"{r['volumetric_efficiency']:>8.4f} {r['suction_loss_j']:>17.3f}"
    )
print(f"{'none':>6} {'-':>12} {no_film['volumetric_efficiency']:>8.4f} {no_film['suction_loss_j']:>17.3f}")

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("(matplotlib is not installed: no figure)")
else:
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    nu = [r["film.viscosity_cst"] for r in rows]
    ax[0].plot(nu, [r["delay_deg"] for r in rows], "o-")
    ax[0].set(xlabel="kinematic viscosity (cSt)", ylabel="opening delay (crank deg)")
    ax[1].plot(nu, [r["volumetric_efficiency"] for r in rows], "o-", label="with the film")
    ax[1].axhline(no_film["volumetric_efficiency"], ls="--", c="k", label="no film")
    ax[1].set(xlabel="kinematic viscosity (cSt)", ylabel="volumetric efficiency")
    ax[1].legend()
    fig.tight_layout()
    fig.savefig("viscosity_study.png", dpi=120)
    print("wrote viscosity_study.png")
