"""The design bounds are a computed fact of the model over the stated envelope; (4)/(17)/(19)
are a certificate, and stated bounds that contradict the model are refused."""
import dataclasses
from dataclasses import dataclass

import pytest

from moto_brake_control import design
from moto_brake_control.config import DesignEnvelope, load_controller_config
from moto_brake_control.sosm import v_min


@dataclass(frozen=True)
class Bike:
    """A vehicle with no load transfer (h = 0), round numbers (the fields design.py reads)."""
    mass: float = 200.0
    wheelbase: float = 1.0
    h: float = 0.0
    g: float = 10.0
    l_f: float = 0.5
    l_r: float = 0.5
    r_f: float = 0.3
    J_f: float = 0.6
    r_r: float = 0.3
    J_r: float = 0.6


@dataclass(frozen=True)
class LinearRoad:
    """mu = k lambda."""
    k: float = 10.0

    def mu(self, slip):
        return self.k * slip

    def dmu(self, slip):
        return self.k


POINT = DesignEnvelope(roads="linear", slip_min=0.1, slip_max=0.1, slip_rate=(2.0,))


def test_phi_bound_matches_the_hand_value_of_32_with_25_26():
    # at v = 20, lambda_f = lambda_r = 0.1: W_f = W_r = 1000 N, mu = 1, a = -10 m/s^2 (26),
    # h = r/(J v) = 0.025, A_f = da/dt per lambda'_f = -W_f k/m = -50 (no load transfer);
    # phi_f = (-2a/v - h r W_f k + (1 - lambda_f)/v A_f) lambda'_f + (1 - lambda_f)/v A_r lambda'_r
    c_ff, c_fr = 1.0 - 75.0 - 0.045 * 50.0, -0.045 * 50.0
    b = design.band_bounds(Bike(), [LinearRoad()], "front", 20.0, 20.0, POINT)
    assert (b.K_own, b.K_cross) == pytest.approx((abs(c_ff), abs(c_fr)))
    assert b.F == pytest.approx(2.0 * (76.25 + 2.25))          # F = D (|c_ii| + |c_ij|)
    assert (b.G1, b.G2) == pytest.approx((0.025, 0.025))       # h over the band, (31)


def _sosm(V, alpha, stated=()):
    # region 0: 25-100 m/s, so G2/G1 = 4 and (4) needs alpha* < 3 G1/G2 = 0.75
    cfg = load_controller_config("sosm").replace(design_envelope=POINT, v_max_design=100.0)
    for w in ("front", "rear"):
        cfg = cfg.replace_wheel(w, V=(V,), alpha_star=(alpha,), G1=stated, G2=stated, F=stated)
    return cfg


def test_the_certificate_and_the_largest_certified_D_follow_4():
    # the certified D is where V meets V_min(F(D)), F linear in D
    vehicle, roads = Bike(), [LinearRoad()]
    b = design.region_bounds(vehicle, roads, _sosm(1.0, 0.5), "front")[0]
    need = v_min(0.5, b.G1, b.G2, b.F)
    for V, ok in ((need * 1.01, True), (need * 0.99, False)):
        c = design.certify(vehicle, roads, _sosm(V, 0.5))[0]
        assert c.certified is ok and c.V_min == pytest.approx(need)
        assert c.D_max == pytest.approx(V / need * POINT.slip_rate[0])
    lines = design.certification_lines(_sosm(need * 0.5, 0.5),
                                       design.certify(vehicle, roads, _sosm(need * 0.5, 0.5)))
    assert lines[0].startswith("sosm: (4) over the design envelope (roads linear, slips [0.1, "
                               "0.1], |dlambda/dt| <= 2 1/s): certified front regions none")
    assert lines[1].startswith(f"sosm.front.V[0] = {need * 0.5:g} not certified: (4) needs V > ")
    assert lines[1].endswith("certified up to D = 1 1/s")
    # alpha* beyond 3 G1/G2: no D certifies it
    out = _sosm(1e9, 0.8)
    c = design.certify(vehicle, roads, out)[0]
    assert not c.certified and c.D_max == 0.0
    assert design.certification_lines(out, [c])[1] == (
        "sosm.front.alpha_star[0] = 0.8 not certified: (4) needs alpha* < 3 G1/G2 = 0.75 "
        "(region 0, 25-100 m/s), for any D")


def test_stated_bounds_are_refused_when_the_model_contradicts_them():
    vehicle, roads = Bike(), {"linear": LinearRoad()}
    b = design.region_bounds(vehicle, list(roads.values()), _sosm(1.0, 0.5), "front")[0]
    assert design.stated_bound_violations(vehicle, roads, _sosm(1.0, 0.5)) == []
    wide = _sosm(1.0, 0.5)
    for w in ("front", "rear"):   # conservative bounds hold for the model: accepted
        wide = wide.replace_wheel(w, G1=(b.G1 / 2,), G2=(b.G2 * 2,), F=(b.F * 2,))
    assert design.stated_bound_violations(vehicle, roads, wide) == []
    fitted = wide.replace_wheel("rear", F=(b.F / 100,))   # a bound back-fitted to a gain
    [why] = design.stated_bound_violations(vehicle, roads, fitted)
    assert why.startswith(f"sosm.rear.F[0] = {b.F / 100:g} is below the model's bound ")
    assert why.endswith("leave F out to use the model's")
    unknown = fitted.replace(design_envelope=dataclasses.replace(POINT, roads="linear,moon"))
    assert design.stated_bound_violations(vehicle, roads, unknown) == [
        "design_envelope.roads: 'moon' is not a road of the model (known: linear)"]
