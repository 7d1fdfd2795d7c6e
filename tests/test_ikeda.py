"""Ikeda's simplified roll damping without the wave component (lossofload.stability.ikeda):
the published example ship of Kawahara, Maekawa & Ikeda (STAB 2009), the amplitude and
frequency scaling each formula implies, the range checks and the clip, the quadratic equivalence."""
import math
import warnings

import pytest
from lossofload.errors import InputError
from lossofload.stability.ikeda import VALIDITY, BilgeKeel, IkedaRangeWarning, demo_bilge_keels, ikeda_roll_damping

# the example ship of Kawahara, Maekawa & Ikeda (2009):
# L/B = 6, B/d = 4, Cb = 0.65, Cm = 0.98, OG/d = -0.2, Lpp 300 m
LPP, BEAM, DRAUGHT = 300.0, 50.0, 12.5
PAPER = dict(length_pp=LPP, beam=BEAM, draught=DRAUGHT, block_coefficient=0.65, midship_coefficient=0.98,
             kg=DRAUGHT * 1.2, bilge_keels=BilgeKeel(span=0.025 * BEAM, length=0.2 * LPP))
W_HAT_TO_W = 1.0 / math.sqrt(BEAM / (2 * 9.81))


def paper(phi_deg=10.0, w_hat=0.6, **kw):
    args = dict(PAPER, roll_amplitude=math.radians(phi_deg), frequency=w_hat * W_HAT_TO_W)
    args.update(kw)
    return ikeda_roll_damping(**args)


def sig4(x):
    return float(f"{x:.4g}")


def test_published_check_to_4_significant_digits():
    r = paper()
    assert r.frequency_hat == pytest.approx(0.6)
    assert sig4(r.friction_hat) == 1.488e-5
    assert sig4(r.eddy_hat) == 9.950e-4
    assert sig4(r.bilge_keel_hat) == 5.653e-3
    assert r.lift == 0.0
    assert sig4(r.d44_hat) == 6.663e-3
    # dimensional: B44 = B44_hat rho Vol B^2 sqrt(2 g / B)
    vol = LPP * BEAM * DRAUGHT * 0.65
    assert r.d44 == pytest.approx(r.d44_hat * 1025.0 * vol * BEAM ** 2 * math.sqrt(2 * 9.81 / BEAM), rel=1e-12)


@pytest.mark.parametrize("k", [0.5, 1.5])
def test_frequency_scaling_of_each_component(k):
    a, b = paper(w_hat=0.6), paper(w_hat=0.6 * k)
    # friction: c_f ~ (phi_a^2 / T)^-1/2 ~ w^-1/2, B_F ~ w c_f ~ w^1/2
    assert b.friction / a.friction == pytest.approx(math.sqrt(k), rel=1e-12)
    # eddy and bilge keel: linear in w_hat
    assert b.eddy / a.eddy == pytest.approx(k, rel=1e-12)
    assert b.bilge_keel / a.bilge_keel == pytest.approx(k, rel=1e-12)


def _f2_exp(x6, x4=-0.2):
    """The amplitude-dependent factors of the bilge-keel regression (Kawahara et al. 2009)."""
    return (0.00255 * x6 ** 2 + 0.122 * x6 + 0.4794) * math.exp((0.00125 * x6 ** 2 - 0.0425 * x6) * x4)


@pytest.mark.parametrize("phi_b", [5.0, 15.0, 20.0])
def test_amplitude_scaling_of_each_component(phi_b):
    a, b = paper(phi_deg=10.0), paper(phi_deg=phi_b)
    k = phi_b / 10.0
    # friction: phi_a c_f with c_f ~ 1 / phi_a: independent of the amplitude
    assert b.friction / a.friction == pytest.approx(1.0, rel=1e-12)
    # eddy: linear in phi_a
    assert b.eddy / a.eddy == pytest.approx(k, rel=1e-12)
    # bilge keel: through f2(phi_a [deg]) and exp(B_BK1) only
    assert b.bilge_keel / a.bilge_keel == pytest.approx(_f2_exp(phi_b) / _f2_exp(10.0), rel=1e-12)
    assert b.bilge_keel / a.bilge_keel != pytest.approx(k, rel=1e-3)  # not simply linear


def test_lift_and_forward_speed():
    a = paper()
    assert a.lift == 0.0 and a.speed == 0.0
    u1, u2 = paper(speed=2.0), paper(speed=4.0)
    assert u1.lift > 0 and u2.lift / u1.lift == pytest.approx(2.0, rel=1e-12)
    # lift does not depend on amplitude or frequency
    assert paper(speed=2.0, phi_deg=15.0, w_hat=0.8).lift == pytest.approx(u1.lift, rel=1e-12)
    # Ikeda's speed corrections of friction and eddy
    w, L = a.frequency, LPP
    assert u1.friction / a.friction == pytest.approx(1 + 4.1 * 2.0 / (w * L), rel=1e-12)
    k = 0.04 * w * L / 2.0
    assert u1.eddy / a.eddy == pytest.approx(k ** 2 / (1 + k ** 2), rel=1e-12)
    assert u1.bilge_keel == pytest.approx(a.bilge_keel, rel=1e-12)
    with pytest.raises(InputError, match="speed"):
        paper(speed=-1.0)


def test_without_bilge_keels():
    r = paper(bilge_keels=None)
    assert r.bilge_keel == 0.0
    assert r.d44 == pytest.approx(paper().d44 - paper().bilge_keel, rel=1e-12)


def test_quadratic_equivalence():
    r = paper(speed=1.0)
    b1, b2 = r.quadratic()
    assert b1 == pytest.approx(r.friction + r.lift)
    assert b1 + 8 / (3 * math.pi) * r.frequency * r.roll_amplitude * b2 == pytest.approx(r.d44, rel=1e-12)
    # energy per cycle of phi_a sin(w t): int (B1 p + B2 |p| p) p dt = pi B_eq w phi_a^2
    w, a = r.frequency, r.roll_amplitude
    n = 20000
    energy = 0.0
    for i in range(n):
        t = (i + 0.5) / n * 2 * math.pi / w
        p = a * w * math.cos(w * t)
        energy += (b1 * p + b2 * abs(p) * p) * p * (2 * math.pi / w) / n
    assert energy == pytest.approx(math.pi * r.d44 * w * a ** 2, rel=1e-6)


def test_roll_damping_object():
    damping = pytest.importorskip("lossofload.model.damping")
    r = paper()
    lin = r.roll_damping()
    assert isinstance(lin, damping.RollDamping) and lin.linear == pytest.approx(r.d44) and lin.quadratic == 0
    q = r.roll_damping("quadratic")
    assert (q.linear, q.quadratic) == pytest.approx(r.quadratic())
    with pytest.raises(InputError, match="model"):
        r.roll_damping("cubic")


@pytest.mark.parametrize("name, kwargs", [
    ("block_coefficient", dict(block_coefficient=0.45)),
    ("block_coefficient", dict(block_coefficient=0.90)),
    ("beam_draught_ratio", dict(draught=BEAM / 2.4, kg=1.2 * BEAM / 2.4)),
    ("beam_draught_ratio", dict(draught=BEAM / 4.6, kg=1.2 * BEAM / 4.6)),
    ("midship_coefficient", dict(midship_coefficient=0.995)),
    ("midship_coefficient", dict(midship_coefficient=0.85)),
    ("og_draught_ratio", dict(kg=DRAUGHT * 2.6)),   # OG/d = -1.6
    ("og_draught_ratio", dict(kg=DRAUGHT * 0.7)),   # OG/d = 0.3
    ("frequency_hat", dict(frequency=1.1 * W_HAT_TO_W)),
    ("bilge_keel_span_ratio", dict(bilge_keels=BilgeKeel(0.005 * BEAM, 0.2 * LPP))),
    ("bilge_keel_span_ratio", dict(bilge_keels=BilgeKeel(0.07 * BEAM, 0.2 * LPP))),
    ("bilge_keel_length_ratio", dict(bilge_keels=BilgeKeel(0.025 * BEAM, 0.45 * LPP))),
    ("bilge_keel_length_ratio", dict(bilge_keels=BilgeKeel(0.025 * BEAM, 0.04 * LPP))),
])
def test_range_errors_and_clip(name, kwargs):
    with pytest.raises(InputError, match=name):
        paper(**kwargs)
    with pytest.warns(IkedaRangeWarning) as record:  # Cb clipped to 0.85 also warns of the eddy term
        r = paper(clip=True, **kwargs)
    assert any(name in str(w.message) for w in record)
    assert [c[0] for c in r.clipped] == [name]
    _, given, used = r.clipped[0]
    lo, hi = VALIDITY[name]
    assert used == (lo if lo is not None and given < lo else hi)
    assert r.d44 > 0


def test_clip_evaluates_the_regressions_at_the_bound():
    with pytest.warns(IkedaRangeWarning):
        clipped = paper(clip=True, bilge_keels=BilgeKeel(0.07 * BEAM, 0.2 * LPP))
    at_bound = paper(bilge_keels=BilgeKeel(0.06 * BEAM, 0.2 * LPP))
    assert clipped.bilge_keel == pytest.approx(at_bound.bilge_keel, rel=1e-12)
    with pytest.warns(IkedaRangeWarning):
        hi_w = paper(clip=True, w_hat=1.2)
    at_one = paper(w_hat=1.0)
    assert hi_w.eddy_hat == pytest.approx(at_one.eddy_hat, rel=1e-12)
    assert hi_w.bilge_keel_hat == pytest.approx(at_one.bilge_keel_hat, rel=1e-12)
    # friction is Kato's formula of the actual frequency, never clipped
    assert hi_w.friction / at_one.friction == pytest.approx(math.sqrt(1.2), rel=1e-12)


def test_negative_eddy_regression_is_set_to_zero():
    # C_R < 0 for Cb above about 0.843, inside the validity range
    with pytest.warns(IkedaRangeWarning, match="eddy"):
        r = paper(block_coefficient=0.85)
    assert r.eddy == 0.0 and r.notes and "C_R" in r.notes[0]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert paper(block_coefficient=0.84).eddy > 0


def test_bad_inputs():
    with pytest.raises(InputError, match="roll_amplitude"):
        paper(phi_deg=0.0)
    with pytest.raises(InputError, match="radians"):
        ikeda_roll_damping(**dict(PAPER, roll_amplitude=10.0, frequency=0.3))
    with pytest.raises(InputError, match="frequency"):
        paper(w_hat=-0.1)
    with pytest.raises(InputError, match="span"):
        BilgeKeel(span=0.0, length=10.0)


def test_demo_ship_in_range():
    bk = demo_bilge_keels()
    assert bk.length == pytest.approx(0.25 * 149.38) and bk.span == 0.45
    for cb in (0.60, 0.65, 0.70):
        # GM 4.49 m, k_xx 12.43 m: T about 12 s, w about 0.53 rad/s
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            r = ikeda_roll_damping(length_pp=149.38, beam=27.5, draught=9.0, block_coefficient=cb,
                                   midship_coefficient=0.98, kg=11.61, roll_amplitude=math.radians(15),
                                   frequency=0.53, bilge_keels=bk)
        assert r.clipped == () and r.bilge_keel > r.eddy > r.friction > 0
    assert "bilge_keel" in str(r) and "d44" in str(r)


@pytest.mark.parametrize("kwargs, match", [
    (dict(beam="27.5"), r"^beam must be a number, got '27.5'"),
    (dict(draught=math.nan), r"^draught must be positive and finite, got nan"),
    (dict(kg=math.inf), r"^kg must be finite \[m\], got inf"),
    (dict(speed=-1.0), r"^speed must be finite and >= 0 \[m/s\], got -1.0"),
])
def test_an_input_that_is_no_finite_number_is_named(kwargs, match):
    with pytest.raises(InputError, match=match):
        paper(**kwargs)
