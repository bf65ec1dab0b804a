"""The LTCA records: per-position results of one pair, and the fitted stiffness function.

Directions: transmission errors are in metres along the transverse line of action (pinion
base radius times the pinion angle; positive = the gear lags its rigid conjugate position).
Forces and the approach act normal to the flanks, which lie at the base helix angle
beta_b to the transverse direction: a normal approach delta is a transverse TE of
delta / cos(beta_b). The normal force from the pinion torque T is T / (r_b1 cos beta_b).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from asymgear.ltca.fourier import PeriodicFit, fit_periodic

ARCSEC = math.pi / (180.0 * 3600.0)
#: point_pair of padding entries (pair -1 is a real pair: the one entering next).
PAD_PAIR = np.iinfo(np.int64).min


def _to_arrays(record: object) -> dict[str, np.ndarray]:
    return {f.name: np.asarray(getattr(record, f.name)) for f in fields(record)}


def _from_arrays(cls: type, d: dict[str, np.ndarray]) -> dict:
    out = {}
    for f in fields(cls):
        value = d[f.name]
        out[f.name] = float(value) if f.type == "float" else bool(value) if f.type == "bool" else np.asarray(value)
    return out


@dataclass(frozen=True)
class LTCAResult:
    """LTCA of one pair at positions tau_i = i / n over one mesh period.

    Pair index k (second axis of the per-pair arrays, K = ceil(eps_gamma) columns): pair k
    entered the mesh k periods before pair 0; pair 0 is the one entering mesh, it starts
    contact at tau_mesh_in = 0 (and is the newest pair at every position). A physical pair
    is pair 0 during period 0, pair 1 during the next, ...: its age is tau + k periods,
    from 0 (engagement) to eps_gamma (disengagement).

    tau : (n,) mesh phase, periods, in [0, 1)
    positions_rad : (n,) rad, pinion rotation from the meshing-in instant (tau 2 pi / z1)
    normal_force : N, F_n, total normal tooth force (Eq. 3)
    base_radius : m, pinion drive base radius r_b1 (TE in arcsec = TE / r_b1)
    base_helix_angle : rad, beta_b
    base_pitch : m, transverse base pitch
    transverse_contact_ratio, overlap_ratio : eps_alpha, eps_beta of the discretized zone
    tau_mesh_in : mesh phase (periods) at which a new pair starts contact (0)
    te_unloaded : (n,) m, geometric TE T_G = min(gap) / cos(beta_b)
    te_loaded : (n,) m, loaded TE T_L = delta / cos(beta_b), delta the normal approach
    deformation : (n,) m, delta_T = |T_G - T_L| (Eq. 1), transverse
    mesh_stiffness : (n,) N/m, K_m = F_n / (delta_T cos beta_b) (Eq. 3, normal force over
        normal deformation: the stiffness that multiplies the normal mesh deflection of Eq. 11)
    load_share : (n, K) L_k, pair force / F_n (0 for a pair not in contact)
    pair_force : (n, K) N, normal force carried by each pair, referred to the line of action
        (a leaving edge's force times its lever ratio, so that the pairs sum to F_n)
    pair_stiffness : (n, K) N/m, K_s = K_m L_k (Eq. 2), 0 for an unloaded pair; its
        single-pair compliance is 1 / K_s = elastic approach / pair force
    pair_engaged : (n, K) bool, the pair's line lies (partly) in the zone of action, or its
        tip edge carries load
    pair_index : (K,) int, the pair of each column: 0 .. K-1; with extended contact 0 .. K
        and last -1 (the pair entering next, touching before its theoretical start)
    point_pair : (n, m) int, pair index of each contact point, PAD_PAIR = padding
    point_side : (n, m) int, ltca.plane ZONE (0), ENTERING_EDGE (-1) or LEAVING_EDGE (1)
    point_s, point_z : (n, m) m, roll distance from T1 (an edge point: its section's position
        outside the zone) and axial position (NaN padding)
    point_length : (n, m) m, line (or edge) length the point stands for
    point_gap : (n, m) m, initial normal gap
    point_force : (n, m) N, normal force of the point
    point_pressure : (n, m) Pa, Hertz peak pressure from the point's line load
    complementarity : (n,) largest violation of w >= 0, F w = 0, relative to the elastic approach
    extended_contact : tip edges outside the zone took part
    zone_start, zone_end : m, roll distances of the theoretical start and end of contact
    edge_radius : m, tip edge radius of the edge contact
    entry_advance : (n,) m, largest distance before zone_start of a loaded entering edge point
    exit_extension : (n,) m, largest distance after zone_end of a loaded leaving edge point
    edge_share : (n,) fraction of F_n carried by tip edges
    """

    tau: np.ndarray
    positions_rad: np.ndarray
    normal_force: float
    base_radius: float
    base_helix_angle: float
    base_pitch: float
    transverse_contact_ratio: float
    overlap_ratio: float
    tau_mesh_in: float
    te_unloaded: np.ndarray
    te_loaded: np.ndarray
    deformation: np.ndarray
    mesh_stiffness: np.ndarray
    load_share: np.ndarray
    pair_force: np.ndarray
    pair_stiffness: np.ndarray
    pair_engaged: np.ndarray
    pair_index: np.ndarray
    point_pair: np.ndarray
    point_side: np.ndarray
    point_s: np.ndarray
    point_z: np.ndarray
    point_length: np.ndarray
    point_gap: np.ndarray
    point_force: np.ndarray
    point_pressure: np.ndarray
    complementarity: np.ndarray
    extended_contact: bool
    zone_start: float
    zone_end: float
    edge_radius: float
    entry_advance: np.ndarray
    exit_extension: np.ndarray
    edge_share: np.ndarray

    @property
    def te_unloaded_arcsec(self) -> np.ndarray:
        """T_G in arc-seconds of pinion rotation."""
        return self.te_unloaded / self.base_radius / ARCSEC

    @property
    def te_loaded_arcsec(self) -> np.ndarray:
        """T_L in arc-seconds of pinion rotation."""
        return self.te_loaded / self.base_radius / ARCSEC

    @property
    def normal_approach(self) -> np.ndarray:
        """(n,) m, elastic normal approach delta_T cos(beta_b) = F_n / K_m."""
        return self.deformation * math.cos(self.base_helix_angle)

    def single_pair(self) -> tuple[np.ndarray, np.ndarray]:
        """K_s(j) of one physical pair from engagement to disengagement (Eq. 2).

        returns : (age (N,) mesh periods since engagement, K_s (N,) N/m), sorted by age
        """
        i, k = np.nonzero(self.pair_engaged)
        age = self.tau[i] + self.pair_index[k]
        order = np.argsort(age)
        return age[order], self.pair_stiffness[i, k][order]

    def to_arrays(self) -> dict[str, np.ndarray]:
        return _to_arrays(self)

    @classmethod
    def from_arrays(cls, d: dict[str, np.ndarray]) -> "LTCAResult":
        return cls(**_from_arrays(cls, d))


@dataclass(frozen=True)
class StiffnessFit:
    """The periodic functions dynamics uses, over one mesh period (tau in periods).

    stiffness : PeriodicFit of K_m, N/m (the secant F_n / delta_n)
    transmission_error : PeriodicFit of the loaded TE T_L, m along the transverse line of action
    tau_mesh_in : mesh phase (periods) at which a new pair starts contact
    tangent : PeriodicFit of the tangent stiffness dF_n / d delta_n at the operating load, N/m (ltca.tangent)
    reference_angle : rad, pinion rotation of tau = 0 in the loaded flank's view (ltca.plane.reference_angle)
    """

    stiffness: PeriodicFit
    transmission_error: PeriodicFit
    tau_mesh_in: float
    tangent: PeriodicFit
    reference_angle: float

    def to_arrays(self) -> dict[str, np.ndarray]:
        return {
            **self.stiffness.to_arrays("stiffness"),
            **self.transmission_error.to_arrays("transmission_error"),
            "tau_mesh_in": np.asarray(self.tau_mesh_in),
            **self.tangent.to_arrays("tangent"),
            "reference_angle": np.asarray(self.reference_angle),
        }

    @classmethod
    def from_arrays(cls, d: dict[str, np.ndarray]) -> "StiffnessFit":
        return cls(
            PeriodicFit.from_arrays(d, "stiffness"),
            PeriodicFit.from_arrays(d, "transmission_error"),
            float(d["tau_mesh_in"]),
            PeriodicFit.from_arrays(d, "tangent"),
            float(d["reference_angle"]),
        )


def periodic_fits(res: LTCAResult, harmonics: int) -> tuple[PeriodicFit, PeriodicFit]:
    """Periodic fits over the mesh phase of an LTCA's K_m (N/m) and loaded TE T_L (m), ``harmonics`` harmonics each."""
    return fit_periodic(res.tau, res.mesh_stiffness, harmonics), fit_periodic(res.tau, res.te_loaded, harmonics)
