"""Named indices of states, outputs, controls and physical surfaces.

Every index into a state, output or input vector is named here once, so the
rest of the code never writes a bare ``x[5]``. Orders follow Eslinger (1984):
states of Eqs. 2-40/2-41, outputs of Eqs. 2-36/2-37 (Eq. 3-2), pseudo-controls
of Eq. 2-40 (healthy) and Eq. 2-41 (failed).
"""

from __future__ import annotations

from enum import Enum, IntEnum


class State(IntEnum):
    """Aircraft perturbation states (Eq. 2-2): rad, ft/s, rad/s."""

    THETA = 0
    U = 1
    ALPHA = 2
    Q = 3
    PHI = 4
    BETA = 5
    P = 6
    R = 7


N_AIRCRAFT_STATES = len(State)
"""The eight aircraft states; the design plant appends six actuator states."""


class Output(IntEnum):
    """Commanded outputs y = v (Eq. 3-2), in the thesis' units.

    u in ft/s, A_np and A_yp in g, q, p, r in rad/s. For the roll maneuver the
    sixth output is r - p*alpha_T (Eq. 4-11).
    """

    U = 0
    A_NP = 1
    Q = 2
    A_YP = 3
    P = 4
    R = 5


N_OUTPUTS = len(Output)


class ModelKind(str, Enum):
    """Which aircraft model: all surfaces working, or right tail floating."""

    HEALTHY = "healthy"
    FAILED = "failed"


class OutputVariant(str, Enum):
    """Standard outputs, or the roll-about-the-velocity-vector variant.

    ROLL replaces r by r - p*alpha_T (Eq. 4-12) and sets Y'_phi = 0 (Ch. IV-2).
    """

    STANDARD = "standard"
    ROLL = "roll"


PSEUDO_CONTROLS: dict[ModelKind, tuple[str, ...]] = {
    # Eq. 2-40: total elevator, total flap, aileron (Eq. 2-3), rudder, canard, thrust.
    ModelKind.HEALTHY: ("de_t", "df_t", "da", "dr", "dc", "dT"),
    # Eq. 2-41: left elevator, right flaperon, left flaperon, rudder, canard, thrust.
    ModelKind.FAILED: ("de_l", "df_r", "df_l", "dr", "dc", "dT"),
}
"""Names of the six controller outputs (rad; thrust dT) for each model."""


class Surface(IntEnum):
    """Physical control effectors of the AFTI/F-16 (Figure 2-2), plus thrust.

    Deflections in rad (positive as in Figure 2-2), thrust as dT: the fraction of the
    excess thrust (max - trim, Table 2-1) commanded, since X'_dT = (max - trim)/m
    is in ft/s^2 per unit dT (the text calls dT pounds; the derivative says otherwise).
    """

    LEFT_TAIL = 0
    RIGHT_TAIL = 1
    LEFT_FLAPERON = 2
    RIGHT_FLAPERON = 3
    RUDDER = 4
    CANARD = 5
    THRUST = 6

    @property
    def label(self) -> str:
        """Lower-case name used in files and topics, e.g. ``left_tail``."""
        return self.name.lower()


N_SURFACES = len(Surface)

SURFACE_LIMIT_CLASS: dict[Surface, str | None] = {
    # Table 3-1 gives limits per surface type; thrust has none.
    Surface.LEFT_TAIL: "elevator",
    Surface.RIGHT_TAIL: "elevator",
    Surface.LEFT_FLAPERON: "flaperon",
    Surface.RIGHT_FLAPERON: "flaperon",
    Surface.RUDDER: "rudder",
    Surface.CANARD: "canard",
    Surface.THRUST: None,
}

MANEUVERS: tuple[str, ...] = (
    "g_command",
    "pitch_pointing",
    "longitudinal_translation",
    "roll",
    "sideforce",
    "yaw_pointing",
    "lateral_translation",
)
"""The seven maneuvers of Chapter IV, in the thesis' order."""

LONGITUDINAL_MANEUVERS = frozenset(MANEUVERS[:3])

FLIGHT_CONDITIONS: tuple[str, ...] = ("0.9M", "0.6M", "1.6M", "0.3M")
"""The four flight conditions, in the thesis' order (Chapter V, Appendix D)."""
