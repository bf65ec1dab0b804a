"""The paper's published numbers and claims, as data, each with where it is stated.

Source: ``asymmetric_helical_gear_dynamics.md`` ("Influence of Pressure Angle on the Dynamic
Characteristics of Asymmetric Helical Gear Transmissions"). Values are in SI. They are
shown beside our results in the report; nothing in the code is tuned to them.

Keys are (quantity, drive-side pressure angle in degrees, with meshing-in impact).
"""

from __future__ import annotations

from dataclasses import dataclass

#: The paper's five cases (other files in cases/, e.g. an optimized design, are not the paper's).
PAPER_CASES = tuple(f"cases/paper_{name}.toml" for name in ("symmetric_20", "asymmetric_25", "asymmetric_30", "asymmetric_35", "asymmetric_40"))


@dataclass(frozen=True)
class PaperValue:
    """One number of the paper.

    quantity : name shared with our result tables (see :data:`QUANTITIES`)
    angle_deg : drive-side pressure angle of the case, deg
    impact : whether the meshing-in impact was in the model
    value : SI value (unit in :data:`QUANTITIES`)
    source : table / figure / section where the paper states it
    """

    quantity: str
    angle_deg: float
    impact: bool
    value: float
    source: str


#: quantity -> (display unit, factor SI -> display unit, meaning)
QUANTITIES: dict[str, tuple[str, float, str]] = {
    "total_contact_ratio": ("-", 1.0, "total contact ratio, drive flank"),
    "transverse_contact_ratio": ("-", 1.0, "transverse contact ratio, drive flank"),
    "mean_stiffness": ("N/m", 1.0, "mean mesh stiffness over a mesh period"),
    "stiffness_fluctuation": ("N/m", 1.0, "peak-to-peak mesh stiffness over a mesh period"),
    "pp_displacement": ("um", 1e6, "peak-to-peak steady-state displacement along the line of action"),
    "poincare_spread": ("um", 1e6, "spread (max - min) of the displacement on the once-per-mesh Poincare section"),
    "peak_impact_load": ("N", 1.0, "peak meshing-in impact load"),
}

_T3 = "Table 3"
_S4 = "Sect. 4"

VALUES: tuple[PaperValue, ...] = (
    # Table 3: geometric contact ratios of the case-study pairs.
    *(PaperValue("total_contact_ratio", a, False, v, _T3) for a, v in ((20, 3.300), (25, 3.122), (30, 2.895), (35, 2.697), (40, 2.522))),
    *(PaperValue("transverse_contact_ratio", a, False, v, _T3) for a, v in ((20, 1.550), (25, 1.371), (30, 1.145), (35, 0.947), (40, 0.772))),
    # Fig. 6 text: "the average stiffness increases from 7.13e8 to 9.41e8 as the pressure angle goes from 25 to 40".
    PaperValue("mean_stiffness", 25, False, 7.13e8, f"{_S4}, Fig. 6"),
    PaperValue("mean_stiffness", 40, False, 9.41e8, f"{_S4}, Fig. 6"),
    # Figs. 7-9 text: displacement fluctuation range and Poincare spread without impact.
    PaperValue("pp_displacement", 30, False, 0.81e-6, f"{_S4}, Fig. 7"),
    PaperValue("pp_displacement", 35, False, 0.58e-6, f"{_S4}, Fig. 8"),
    PaperValue("pp_displacement", 40, False, 1.02e-6, f"{_S4}, Fig. 9"),
    PaperValue("poincare_spread", 30, False, 5e-9, f"{_S4}, Fig. 7"),
    PaperValue("poincare_spread", 35, False, 2e-9, f"{_S4}, Fig. 8"),
    PaperValue("poincare_spread", 40, False, 1e-8, f"{_S4}, Fig. 9"),
    # Fig. 10 text: peak meshing impact "decreasing from approximately 713.41 N to 537.22 N" (30 -> 35), "nearly 1481.67 N" at 40.
    PaperValue("peak_impact_load", 30, True, 713.41, f"{_S4}, Fig. 10"),
    PaperValue("peak_impact_load", 35, True, 537.22, f"{_S4}, Fig. 10"),
    PaperValue("peak_impact_load", 40, True, 1481.67, f"{_S4}, Fig. 10"),
    # Figs. 11-14 text: vibration amplitude with impact; Poincare section displacement at 25.
    PaperValue("pp_displacement", 25, True, 2.50e-6, f"{_S4}, Fig. 11"),
    PaperValue("pp_displacement", 30, True, 1.85e-6, f"{_S4}, Fig. 12"),
    PaperValue("pp_displacement", 35, True, 2.16e-6, f"{_S4}, Fig. 13"),
    PaperValue("pp_displacement", 40, True, 2.83e-6, f"{_S4}, Fig. 14"),
    PaperValue("poincare_spread", 25, True, 0.04e-6, f"{_S4}, Fig. 11"),
)

#: The paper's qualitative claims, by figure: (figure, claim). The report checks each.
CLAIMS: dict[str, str] = {
    "Fig. 3": "the asymmetric pair (25 deg) has a higher mean mesh stiffness and a smoother variation than the symmetric pair",
    "Figs. 4-5": "the asymmetric pair vibrates with smaller amplitude than the symmetric pair",
    "Fig. 6": "from 25 to 40 deg the mean stiffness rises and its fluctuation grows",
    "Figs. 7-9": "without impact the amplitude falls from 30 to 35 deg and rises again at 40 deg",
    "Fig. 10": "the peak impact load falls from 30 to 35 deg and rises sharply at 40 deg",
    "Figs. 11-14": "with impact the amplitude is least at 30 deg among 25-40 deg",
    "Fig. 15": "impact amplifies vibration at every angle; the amplitude is least within 30-35 deg",
}


#: Drive-side pressure angles (deg) of the cases each figure of the paper shows; a figure
#: not listed shows every case.
FIGURE_ANGLES: dict[str, tuple[float, ...]] = {
    "Fig. 3": (20.0, 25.0),
    "Figs. 4-5": (20.0, 25.0),
    "Fig. 6": (25.0, 30.0, 35.0, 40.0),
    "Figs. 7-9": (30.0, 35.0, 40.0),
    "Fig. 10": (25.0, 30.0, 35.0, 40.0),
    "Figs. 11-14": (25.0, 30.0, 35.0, 40.0),
}


def value(quantity: str, angle_deg: float, impact: bool = False) -> PaperValue | None:
    """The paper's value for a quantity at a drive pressure angle, or None when it gives none."""
    for v in VALUES:
        if v.quantity == quantity and abs(v.angle_deg - angle_deg) < 1e-9 and v.impact == impact:
            return v
    return None


#: Case-file keys whose values the paper gives, with where. Every other key of a paper case
#: is an assumption of ours, and the report lists it with its value.
GIVEN: dict[str, str] = {
    "pair.pinion_teeth": "Table 2",
    "pair.gear_teeth": "Table 2",
    "pair.normal_module_mm": "Table 2",
    "pair.helix_angle_deg": "Table 2",
    "pair.face_width_mm": "Table 2",
    "rack.pressure_angle_drive_deg": "Table 2, Sect. 4",
    "rack.pressure_angle_coast_deg": "Table 2",
    "rack.addendum_coefficient": "Table 2",
    "rack.dedendum_coefficient": "Table 2 (h_a* + c* = 1 + 0.25)",
    "material.poisson_ratio": "Table 2",
    "operating.pinion_speed_rpm": "Table 2",
    "supports.pinion_radial_stiffness_N_per_m": "Table 1",
    "supports.pinion_axial_stiffness_N_per_m": "Table 1",
    "supports.gear_radial_stiffness_N_per_m": "Table 1",
    "supports.gear_axial_stiffness_N_per_m": "Table 1",
    "supports.damping_ratio": "Eq. (14) text (mesh damping ratio 0.1)",
}
