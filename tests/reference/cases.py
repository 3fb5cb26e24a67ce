"""Small runs whose diagnostics.csv is stored here as reference output.

A refactor must reproduce every one of them bitwise (tests/python/test_reference.py);
they are refreshed (`/usr/bin/python3 -m tests.reference.refresh`) only for an
intended physics change, named in the commit that refreshes them. The outputs are
stored per instruction set (isa.py: the last bits depend on it); a set for a new
one is recorded from the unchanged code with `refresh --add-isa`.

Together they reach every scene, formulation, kernel, integrator, wall kind and
optional term (artificial and laminar viscosity, XSPH, re-initialisation,
surface tension, background pressure, density diffusion, periodic axes, mirror
and dummy walls).
"""

CASES = {
    "hydrostatic_cl": ("hydrostatic", {"resolution": 16, "t_end": 1.0, "density_ratio": 0.5}),
    "hydrostatic_monaghan_pc_cubic_noslip": (
        "hydrostatic",
        {"resolution": 16, "t_end": 1.0, "formulation": "monaghan", "density_ratio": 0.5,
         "integrator": "predictor_corrector", "kernel": "cubic_spline", "walls": "no_slip"}),
    "hydrostatic_rk4_quintic_shepard": (
        "hydrostatic",
        {"resolution": 12, "t_end": 0.5, "formulation": "monaghan", "integrator": "rk4",
         "kernel": "quintic_spline", "density_reinit_interval": 5, "density_reinit_method": "shepard",
         "background_pressure": 0.5}),
    "rising_bubble_cl": ("rising_bubble", {"resolution": 6, "t_end": 0.4}),
    "rising_bubble_monaghan_full_viscous": (
        "rising_bubble",
        {"resolution": 6, "t_end": 0.4, "formulation": "monaghan", "density_ratio": 0.5,
         "symmetry": False, "reynolds": 100.0}),
    "interfacial_wave_cl": ("interfacial_wave", {"resolution": 20, "t_end": 0.4}),
    "interfacial_wave_monaghan": ("interfacial_wave", {"resolution": 20, "t_end": 0.4, "formulation": "monaghan"}),
    "rayleigh_taylor_cl": ("rayleigh_taylor", {"resolution": 16, "t_end": 0.4}),
    "rayleigh_taylor_monaghan_periodic": (
        "rayleigh_taylor", {"resolution": 16, "t_end": 0.4, "formulation": "monaghan", "side_walls": "periodic"}),
    "static_drop_csf_cl": ("static_drop", {"resolution": 8, "t_end": 0.4, "surface_tension": 1.0}),
    "static_drop_csf_monaghan_walls": (
        "static_drop", {"resolution": 8, "t_end": 0.4, "surface_tension": 1.0, "formulation": "monaghan",
                        "walls": "free_slip"}),
    "static_drop_cohesion": (
        "static_drop", {"resolution": 8, "t_end": 0.4, "surface_tension": 1.0, "surface_tension_model": "cohesion"}),
    "square_drop_csf": ("square_drop", {"resolution": 8, "t_end": 0.4, "surface_tension": 1.0}),
    "hysing_case1_monaghan": ("hysing_bubble", {"resolution": 6, "t_end": 0.3, "formulation": "monaghan"}),
    "hysing_case2": ("hysing_bubble", {"resolution": 6, "t_end": 0.3, "test_case": 2}),
    "hydrostatic_hu_adams": ("hydrostatic", {"resolution": 16, "t_end": 0.5, "formulation": "hu_adams",
                                             "density_ratio": 0.5}),
    "hydrostatic_grenier_diffusion": (
        "hydrostatic", {"resolution": 16, "t_end": 0.5, "formulation": "grenier", "density_ratio": 0.1,
                        "density_diffusion": 0.1}),
    "rising_bubble_rezavand": ("rising_bubble", {"resolution": 6, "t_end": 0.3, "formulation": "rezavand_riemann"}),
    "dam_break_dry_dummy_diffusion": (
        "dam_break", {"resolution": 16, "t_end": 0.6, "light_phase": "none", "density_diffusion": 0.1,
                      "wall_model": "dummy"}),
    "dam_break_air_no_slip": ("dam_break", {"resolution": 10, "t_end": 0.3, "walls": "no_slip",
                                            "wall_model": "dummy"}),
}


def assignments(sets: dict) -> list[str]:
    """--set arguments; every case also writes its initial and final frame (output.frame_interval = t_end)."""
    def text(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        return str(v)
    out = ["--set", f"output.frame_interval={sets['t_end']}"]
    for k, v in sets.items():
        out += ["--set", f"{k}={text(v)}"]
    return out
