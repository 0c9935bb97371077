#!/usr/bin/env python3
"""Generates data/vehicles/lass-161c.json, the built-in LASS vehicle data set.

The seed (D2-118387-1A) names the tables the data block holds (Table III: W, XCG, YCG, ZCG, MXX,
MYY, MZZ, MXZ; EL(12,3), ELO(2,3); Tables X and XI) but does not reproduce their numbers. This
script is the provenance of every number in the built-in set: sizing constants below, each with
its basis, and the closed-form aerodynamic models that fill the tables. docs/vehicle-data.md
explains the choices. Standard library only, deterministic output; rerun after editing:

    python3 scripts/make_vehicle_data.py > data/vehicles/lass-161c.json
"""
import json
import math

G0 = 32.174049  # ft/s^2, weight <-> mass
LB_TO_SLUG = 1.0 / G0

# ---- Sizing (basis: the 1975 POST sample two-stage shuttle in data/reference/, rescaled so
# the seed's timeline closes: T/W ~1.33 at liftoff, 2.5 g before 212 s, booster burnout ~212 s).
BOOSTER_DRY_LB = 660_000.0        # POST booster structure 665,000 lb
BOOSTER_PROPELLANT_LB = 3_240_000.0  # POST 2,249,000 lb, scaled up for a ~215 s burn
ORBITER_DRY_LB = 290_000.0        # POST orbiter 310,300 lb dry, incl. payload and reserves
ORBITER_PROPELLANT_LB = 860_000.0  # POST 809,000 lb
# ---- Orbiter limits for an abort (stages.orbiter.limits; basis of each: docs/vehicle-data.md,
# "Orbiter limits"): Shuttle orbiter entry limits scaled to this vehicle.
ORBITER_LIMITS = dict(
    max_q_psf=500.0,                   # above the 470 psf nominal (mated) peak; Shuttle glide envelope
    max_heating_rate_btu_ft2_s=70.0,   # Shuttle entry reference heating limit; nominal peak 18.6
    max_normal_load_g=2.5,             # Shuttle orbiter entry structural limit
    max_q_alpha_psf_deg=3000.0,        # 4x the nominal ascent peak (745 psf deg)
    max_landing_weight_lb=ORBITER_DRY_LB + 20_000.0,  # dry + residuals a dump leaves (2.3 %)
    min_glide_alpha_deg=17.0,          # PBC's 22-50 deg commands with a 5 deg tracking allowance
    max_glide_alpha_deg=55.0,
    min_glide_flight_path_deg=-20.0,   # descending or level, not diving ...
    max_glide_flight_path_deg=5.0,     # ... nor climbing
    dump_rate_lb_s=1000.0,             # pressure-fed through both engines, ~1/4 of their burn flow
)
# Structural q-alpha of the mated stack under thrust (its ascent load limit; docs/vehicle-data.md,
# "Structural q-alpha"): Shuttle-class ascent design envelopes run to about 3,000-3,500 psf deg;
# 3,200 is about 4x this data set's calm-day peak (828 psf deg at 71 s).
MATED_MAX_Q_ALPHA_PSF_DEG = 3200.0
BOOSTER_ENGINE = dict(thrust_vac_lbf=600_000.0, isp_vac_s=439.0, exit_area_ft2=19.4,
                      gimbal_limit_deg=10.0, min_throttle=0.4)  # POST: 12 x 456,000 lbf, 439 s
# Orbiter: POST's 1,431,000 lbf, 459 s, 154.6 ft^2 over the seed's 2 engines, the thrust raised
# from 715,500 to 900,000 lbf for the 6-DOF nominal (docs/vehicle-data.md).
ORBITER_ENGINE = dict(thrust_vac_lbf=900_000.0, isp_vac_s=459.0, exit_area_ft2=77.3,
                      gimbal_limit_deg=10.0, min_throttle=0.4)

# ---- Engine locations (vehicle axes: X forward from the gimbal plane, Y right, Z down).
# Booster: a ring of 12 (radius 14 ft). Engine i lies right (+Y) or left (-Y) of the X-Z plane as
# the seed's roll-gimbal sign list of 5.7.3.4.3 requires: + - + + - - + + - - + -.
RING_DEG = [15, -15, 45, 75, -45, -75, 105, 135, -105, -135, 165, -165]  # from +Z toward +Y
BOOSTER_POSITIONS = [[0.0, round(14.0 * math.sin(math.radians(a)), 4),
                      round(14.0 * math.cos(math.radians(a)), 4)] for a in RING_DEG]
# Orbiter: two engines side by side (y = +/-7 ft), roll by differential pitch gimbal (5.7.3.4.4).
ORBITER_POSITIONS = [[0.0, 7.0, 0.0], [0.0, -7.0, 0.0]]


def mass_table(m_full, m_empty, x_full, x_empty, z_cg, inertia_full, inertia_empty):
    """FAT break points, linear in mass between the empty and full states, slightly beyond both."""
    lo, hi = 0.97 * m_empty, 1.02 * m_full
    pts = [lo + (hi - lo) * k / 6 for k in range(7)]
    f = [(m - m_empty) / (m_full - m_empty) for m in pts]
    lin = lambda a, b: [round(b + (a - b) * fk, 4) for fk in f]
    return {
        "mass_slug": [round(m, 2) for m in pts],
        "xcg_ft": lin(x_full, x_empty),
        "ycg_ft": [0.0] * len(pts),            # seed 4.0 item 1: CG travel along body X only
        "zcg_ft": [z_cg] * len(pts),
        "ixx_1e6_slug_ft2": lin(inertia_full[0], inertia_empty[0]),
        "iyy_1e6_slug_ft2": lin(inertia_full[1], inertia_empty[1]),
        "izz_1e6_slug_ft2": lin(inertia_full[2], inertia_empty[2]),
        "ixz_1e6_slug_ft2": lin(inertia_full[3], inertia_empty[3]),
    }


def ramp(m, lo, hi):
    """0 at Mach <= lo, 1 at Mach >= hi, linear between."""
    return min(max((m - lo) / (hi - lo), 0.0), 1.0)


# ---- Large-alpha and tail-first model of the envelope rules (docs/models/aerodynamics.md):
# C_N = C_N90 sin(a)|sin(a)| acting at the planform centroid, C_X = +C_A,tail cos^2(a) with the
# air from behind. C_N90: flat plate normal to the flow, ~1.2 subsonic (low-aspect-ratio plate,
# Hoerner), rising to the modified-Newtonian Cp_max ~1.8 by Mach 5 (the orbiter's a2, d3 above).
def normal_force_90(m):
    return round(1.2 + 0.6 * ramp(m, 0.6, 5.0), 4)


def large_alpha(mach, blend, ca_sub, ca_hyp, cp_x):
    # Tail first, the axial force is base drag: ~1 on the base area subsonic, Newtonian 1.8 on it
    # hypersonic, referred to the wing area (ca_sub, ca_hyp).
    return {"blend_deg": blend,
            "normal_force_90deg": [normal_force_90(m) for m in mach],
            "axial_force_tail_first": [round(ca_sub + (ca_hyp - ca_sub) * ramp(m, 0.8, 3.0), 4)
                                       for m in mach],
            "center_of_pressure_x_ft": cp_x}


def mated():
    gross = BOOSTER_DRY_LB + BOOSTER_PROPELLANT_LB + ORBITER_DRY_LB + ORBITER_PROPELLANT_LB
    burnout = gross - BOOSTER_PROPELLANT_LB
    # Radii of gyration ~20/22 ft (roll), ~75/85 ft (pitch) for a 270 ft stack, full/empty.
    mp = mass_table(gross * LB_TO_SLUG, burnout * LB_TO_SLUG, 105.0, 118.0, -5.0,
                    (63.0, 880.0, 900.0, 5.0), (27.0, 406.0, 420.0, 3.0))
    # COEF (Table X form): 18 Mach points; rows alpha = 0 and 1 deg, linear in alpha about trim.
    mach = [0.0, 0.4, 0.6, 0.8, 0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 6.0,
            10.0, 20.0]
    # Zero-lift drag of the POST mated vehicle (alpha = 0 row), interpolated onto these Mach.
    post_m = [0, 0.5, 0.7, 0.8, 1, 1.2, 1.5, 2.0, 3, 5, 7, 10]
    post_cd0 = [0.180, 0.18, 0.200, 0.251, 0.495, 0.502, 0.485, 0.456, 0.391, 0.272, 0.231, 0.231]
    # POST lift at alpha 0 and 5 deg -> CL0 and slope per degree.
    post_cl0 = [0.015, 0.04, 0.01, -0.045, 0.08, 0.038, -0.02, -0.108, -0.145, -0.15, -0.15, -0.15]
    post_cl5 = [0.545, 0.75, 0.53, 0.365, 0.69, 0.638, 0.43, 0.242, 0.11, 0.025, 0.00, 0.00]
    interp = lambda xs, ys, x: ys[-1] if x >= xs[-1] else next(
        ys[i] + (ys[i + 1] - ys[i]) * (x - xs[i]) / (xs[i + 1] - xs[i])
        for i in range(len(xs) - 1) if xs[i] <= x <= xs[i + 1])
    cd0 = [interp(post_m, post_cd0, m) for m in mach]
    cl0 = [interp(post_m, post_cl0, m) for m in mach]
    cla = [(interp(post_m, post_cl5, m) - interp(post_m, post_cl0, m)) / 5.0 for m in mach]
    r = lambda v: round(v, 5)
    # Body axes at small alpha: CX = -CD, CZ = -CL (alpha in deg, linear extension beyond 1 deg).
    aero = {
        "alpha_rule": "linear_envelope",
        "reference": {"area_ft2": 4500.0, "chord_ft": 100.0, "span_ft": 150.0,
                      "moment_ref_ft": [125.0, 0.0, -5.0]},
        "mach": mach,
        "alpha_deg": [0.0, 1.0],
        "cx": [[r(-c) for c in cd0], [r(-c) for c in cd0]],
        "cz": [[r(-c) for c in cl0], [r(-(c + s)) for c, s in zip(cl0, cla)]],
        "cm": 0.0,                      # about the aerodynamic centre REF, forward of the CG
        "cy_per_deg_beta": -0.02,
        "cl_per_deg_beta": -0.001,
        "cn_per_deg_beta": 0.0,
        "clp_per_rad": 0.0, "clr_per_rad": 0.0, "cnp_per_rad": 0.0, "cnr_per_rad": 0.0,
        "cmq_per_rad": 0.0,
        # Linear about trim to 15 deg (the slender stack's attached-flow range), blended into the
        # large-alpha model by 45 deg. Base: 12 nozzles on a 14 ft ring, ~900 ft^2 (0.2 S).
        # Centre of pressure: the stack's planform centroid, near mid-length of the 270 ft stack
        # pulled aft by the booster's wings and fins.
        "large_alpha": large_alpha(mach, [15.0, 45.0], 0.2, 0.36, 110.0),
        "axial_force_scale": 1.0,   # the multipliers a Monte Carlo study disperses
        "normal_force_scale": 1.0,
    }
    return {
        "acceleration_limit_g": 2.5,
        "max_angular_accel_deg_s2": 10.0,
        "max_q_alpha_psf_deg": MATED_MAX_Q_ALPHA_PSF_DEG,
        "engines": dict(BOOSTER_ENGINE, positions_ft=BOOSTER_POSITIONS,
                        thrust_factors=[1.0] * len(BOOSTER_POSITIONS)),
        "mass_properties": mp,
        "aero": aero,
    }


# Orbiter ("161C" delta wing) longitudinal model: body-axis coefficients from
#   CL = a1 sin(a) cos(a) + a2 sin^2(a) cos(a)          (potential + Newtonian/vortex lift)
#   CD = d0 + k CL^2 + d3 sin^3(a)                      (zero-lift, induced, Newtonian drag)
# with Mach-dependent parameters below; CX = -CD cos a + CL sin a, CZ = -CL cos a - CD sin a.
ORBITER_NEUTRAL_POINT_FT = 63.5
ORB_MACH = [0.3, 0.6, 0.8, 0.9, 1.0, 1.1, 1.2, 1.5, 2.0, 3.0, 5.0, 8.0, 12.0, 20.0, 30.0]
ORB_A1 = [2.3, 2.4, 2.6, 2.8, 2.9, 2.7, 2.5, 2.1, 1.7, 1.2, 0.7, 0.45, 0.35, 0.35, 0.35]
ORB_A2 = [0.8, 0.8, 0.9, 1.0, 1.2, 1.4, 1.5, 1.6, 1.7, 1.8, 1.8, 1.8, 1.8, 1.8, 1.8]
ORB_D0 = [0.060, 0.065, 0.070, 0.090, 0.140, 0.160, 0.150, 0.130, 0.110, 0.090, 0.080, 0.075,
          0.070, 0.070, 0.070]
ORB_K = [0.15, 0.16, 0.17, 0.19, 0.22, 0.24, 0.24, 0.22, 0.18, 0.12, 0.05, 0.0, 0.0, 0.0, 0.0]
ORB_D3 = [0.6, 0.6, 0.7, 0.8, 1.0, 1.2, 1.3, 1.5, 1.6, 1.7, 1.8, 1.8, 1.8, 1.8, 1.8]
ORB_ALPHA = [0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0, 55.0, 60.0]


def orbiter_cl_cd(alpha_deg, j):
    a = math.radians(alpha_deg)
    cl = ORB_A1[j] * math.sin(a) * math.cos(a) + ORB_A2[j] * math.sin(a) ** 2 * math.cos(a)
    cd = ORB_D0[j] + ORB_K[j] * cl * cl + ORB_D3[j] * math.sin(a) ** 3
    return cl, cd


def orbiter():
    gross = ORBITER_DRY_LB + ORBITER_PROPELLANT_LB
    mp = mass_table(gross * LB_TO_SLUG, ORBITER_DRY_LB * LB_TO_SLUG, 85.0, 65.0, -1.5,
                    (11.6, 89.0, 98.0, 1.0), (4.4, 18.0, 22.0, 0.5))
    cx, cz = [], []
    for al in ORB_ALPHA:
        row_x, row_z = [], []
        for j in range(len(ORB_MACH)):
            cl, cd = orbiter_cl_cd(al, j)
            a = math.radians(al)
            row_x.append(round(-cd * math.cos(a) + cl * math.sin(a), 5))
            row_z.append(round(-cl * math.cos(a) - cd * math.sin(a), 5))
        cx.append(row_x)
        cz.append(row_z)
    aero = {
        "alpha_rule": "spacecraft_envelope",
        # Moment reference at the neutral point (C_m = 0 about it at every alpha): 1.5 ft (2.7 %
        # of the chord) aft of the dry CG (65 ft), so the dry orbiter is slightly stable, as
        # Shuttle-like orbiters are near the landing CG; forward CGs (propellant aboard) are
        # more stable and need the surfaces or the gimbals to trim.
        "reference": {"area_ft2": 4840.0, "chord_ft": 55.0, "span_ft": 100.0,
                      "moment_ref_ft": [ORBITER_NEUTRAL_POINT_FT, 0.0, -1.5]},
        "mach": ORB_MACH,
        "alpha_deg": ORB_ALPHA,
        "cx": cx,
        "cz": cz,
        "cm": 0.0,  # about the neutral point: the moment about the CG is the normal force's
        "cy_per_deg_beta": -0.015,
        "cl_per_deg_beta": -0.0015,
        "cn_per_deg_beta": 0.0005,
        "clp_per_rad": -0.3, "clr_per_rad": 0.1, "cnp_per_rad": -0.05, "cnr_per_rad": -0.4,
        "cmq_per_rad": -0.5,
        # Tables to 60 deg, blended into the large-alpha model by 90 deg. Base (tail-first) area
        # ~600 ft^2 (0.12 S): C_A,tail 0.12 subsonic, 0.22 hypersonic. Centre of pressure: the
        # planform centroid, estimated 7 ft aft of the dry CG (the delta wing's centroid a third
        # of its ~97 ft root chord forward of its trailing edge, with the forebody).
        "large_alpha": large_alpha(ORB_MACH, [60.0, 90.0], 0.12, 0.22, 58.0),
        "axial_force_scale": 1.0,
        "normal_force_scale": 1.0,
    }
    return {
        "acceleration_limit_g": 3.0,
        "max_angular_accel_deg_s2": 10.0,
        "max_q_alpha_psf_deg": ORBITER_LIMITS["max_q_alpha_psf_deg"],
        "engines": dict(ORBITER_ENGINE, positions_ft=ORBITER_POSITIONS,
                        thrust_factors=[1.0] * len(ORBITER_POSITIONS)),
        "mass_properties": mp,
        "aero": aero,
        "aerosurfaces": aerosurfaces(),
    }


# ---- Aerosurface authority (largest moment coefficient increments, about the CG, on this
# vehicle's S, c, b). Basis: the Shuttle orbiter's elevons (-35 deg up to +20 deg down), body flap
# (-11.7 to +22.5 deg), elevons differentially (+-10 deg about trim) and rudder (+-27 deg, used
# below Mach 5), with effectiveness of the Shuttle aerodynamic data book's order: Cm_de ~ -0.006
# per deg subsonic, -0.003 hypersonic; Cm_dbf ~ -0.0011 to -0.0015; Cl_da ~ 0.002 subsonic,
# 0.001 hypersonic; Cn_dr ~ 0.001 subsonic, nil hypersonic (the rudder in the wing's wake). Full
# deflections taken at 70 % of the linear value (separation at large deflection). A geometrically
# similar orbiter has the same coefficients on its own reference S, c, b.
SURF_MACH = [0.3, 0.9, 1.2, 2.0, 5.0, 10.0, 20.0, 30.0]
SURF_PITCH_UP = [0.15, 0.14, 0.10, 0.08, 0.07, 0.07, 0.07, 0.07]
SURF_PITCH_DOWN = [0.10, 0.09, 0.07, 0.06, 0.06, 0.06, 0.06, 0.06]
SURF_ROLL = [0.02, 0.018, 0.012, 0.01, 0.008, 0.008, 0.008, 0.008]
SURF_YAW = [0.025, 0.022, 0.012, 0.006, 0.0, 0.0, 0.0, 0.0]


def aerosurfaces():
    return {"mach": SURF_MACH, "pitch_up_dcm": SURF_PITCH_UP, "pitch_down_dcm": SURF_PITCH_DOWN,
            "roll_dcl": SURF_ROLL, "yaw_dcn": SURF_YAW}


def main():
    data = {
        "schema": "lass-vehicle/1",
        "name": "lass-161c",
        "description": ("Built-in LASS data set: 12-engine reusable booster + 2-engine 161C-class "
                        "delta-wing orbiter, sized from public 1970-75 two-stage shuttle figures; "
                        "see docs/vehicle-data.md."),
        "stages": {
            "booster": {"dry_weight_lb": BOOSTER_DRY_LB,
                        "propellant_weight_lb": BOOSTER_PROPELLANT_LB},
            "orbiter": {"dry_weight_lb": ORBITER_DRY_LB,
                        "propellant_weight_lb": ORBITER_PROPELLANT_LB,
                        "limits": ORBITER_LIMITS},
        },
        "configurations": {"mated": mated(), "orbiter": orbiter()},
    }
    print(json.dumps(data, indent=1))


if __name__ == "__main__":
    main()
