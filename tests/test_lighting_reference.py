"""The float64 reference against hand-computed values and the model's properties (no bpy)."""
import math

import numpy as np
import pytest

from glsl_reference import lighting as ref

# Materials and light chosen so every term is easy to add up by hand.
MAT = dict(emissive=[0.1] * 3, ambient=[0.2] * 3, diffuse=[0.5] * 3, specular=[0.25] * 3, shininess=2.0)
GA = [0.5] * 3


def point_light(pos, kc=1.0, kl=0.0, kq=0.0):
    return dict(position=pos, ambient=[0.1] * 3, color=[1.0] * 3, kc=kc, kl=kl, kq=kq, directional=False)


def one(P, N, T=(1, 1, 1), *, eye, light, material=MAT, model="blinn"):
    return ref.shade([P], [N], [T], eye=eye, light=light, material=material,
                     global_ambient=GA, model=model)[0]


def test_head_on_light_and_viewer():
    # emissive 0.1 + Ga*Ma 0.1 + att*(La*Ma 0.02 + diffuse 0.5*1 + specular 0.25*1^2)
    c = one((0, 0, 0), (0, 0, 1), eye=(0, 0, 2), light=point_light((0, 0, 4)))
    np.testing.assert_allclose(c, 0.97, rtol=0, atol=1e-15)


def test_attenuation_by_hand():
    # d = 4: att = 1 / (1 + 0.5*4 + 0.25*16) = 1/7
    c = one((0, 0, 0), (0, 0, 1), eye=(0, 0, 2), light=point_light((0, 0, 4), 1.0, 0.5, 0.25))
    np.testing.assert_allclose(c, 0.2 + 0.77 / 7, rtol=0, atol=1e-15)


def test_texture_scales_all_but_specular():
    c = one((0, 0, 0), (0, 0, 1), (0.5, 0.0, 1.0), eye=(0, 0, 2), light=point_light((0, 0, 4)))
    np.testing.assert_allclose(c, [0.5 * 0.72 + 0.25, 0.25, 0.97], rtol=0, atol=1e-15)


@pytest.mark.parametrize("model, spec", [("blinn", (1 + 1 / math.sqrt(2)) / 2),  # cos^2(22.5 deg)
                                         ("phong", 0.5)])                          # cos^2(45 deg)
def test_light_at_45_degrees(model, spec):
    sun = dict(point_light((1, 0, 1)), directional=True)
    c = one((0, 0, 0), (0, 0, 1), eye=(0, 0, 2), light=sun, model=model)
    np.testing.assert_allclose(c, 0.22 + 0.5 / math.sqrt(2) + 0.25 * spec, rtol=0, atol=1e-15)


def test_unlit_side_has_only_emissive_and_ambient():
    c = one((0, 0, 0), (0, 0, -1), eye=(0, 0, 2), light=point_light((0, 0, 4)))
    np.testing.assert_allclose(c, 0.22, rtol=0, atol=1e-15)


def test_terms_add_and_are_linear_in_the_material():
    rng = np.random.default_rng(3)
    P, N, T = rng.normal(size=(50, 3)), rng.normal(size=(50, 3)), rng.random((50, 3))
    lgt = point_light((2, 3, 4), 1.0, 0.1, 0.01)
    kw = dict(eye=(0, 0, 5), light=lgt, global_ambient=GA)
    base, dif, spec = ref.terms(P, N, T, material=MAT, **kw)
    np.testing.assert_array_equal(ref.shade(P, N, T, material=MAT, **kw), base + dif + spec)
    dark = dict(MAT, diffuse=[0] * 3, specular=[0] * 3)
    np.testing.assert_allclose(ref.shade(P, N, T, material=dark, **kw), base, atol=1e-15)
    # Doubling the diffuse colour doubles the diffuse term and nothing else.
    twice = dict(MAT, diffuse=[1.0] * 3)
    np.testing.assert_allclose(ref.shade(P, N, T, material=twice, **kw), base + 2 * dif + spec, atol=1e-15)


def test_directional_light_ignores_attenuation():
    rng = np.random.default_rng(4)
    P, N, T = rng.normal(size=(20, 3)), rng.normal(size=(20, 3)), rng.random((20, 3))
    a = dict(point_light((1, 2, 3)), directional=True)
    b = dict(a, kc=5.0, kl=2.0, kq=7.0)
    kw = dict(eye=(0, 0, 5), material=MAT, global_ambient=GA)
    np.testing.assert_array_equal(ref.shade(P, N, T, light=a, **kw), ref.shade(P, N, T, light=b, **kw))


def test_phong_and_blinn_agree_when_viewer_on_reflection():
    rng = np.random.default_rng(5)
    N = rng.normal(size=(30, 3))
    N /= np.linalg.norm(N, axis=1, keepdims=True)
    L = rng.normal(size=(30, 3))
    L /= np.linalg.norm(L, axis=1, keepdims=True)
    L *= np.sign(np.sum(N * L, axis=1))[:, None]          # keep the lit side
    R = 2 * np.sum(N * L, axis=1)[:, None] * N - L
    for i in range(30):
        kw = dict(eye=R[i] * 3.0, light=dict(point_light(L[i]), directional=True), material=MAT)
        b = one((0, 0, 0), N[i], model="blinn", **kw)
        p = one((0, 0, 0), N[i], model="phong", **kw)
        np.testing.assert_allclose(b, p, rtol=0, atol=1e-14)


@pytest.mark.parametrize("field, change", [
    ("P", lambda a: a.update(P=[[np.nan, 0, 0]])),
    ("N", lambda a: a.update(N=[[0, np.inf, 0]])),
    ("N", lambda a: a.update(N=[[0, 0, 1], [0, 0, 1]])),
    ("model", lambda a: a.update(model="lambert")),
    ("light.kc", lambda a: a["light"].update(kc=-1.0)),
    ("light.kc, light.kl, light.kq", lambda a: a["light"].update(kc=0.0)),
    ("light.color", lambda a: a["light"].update(color=[1, -0.1, 1])),
    ("light.position", lambda a: a["light"].update(position=[0, np.nan, 0])),
    ("material.shininess", lambda a: a["material"].update(shininess=-2.0)),
    ("material.diffuse", lambda a: a["material"].update(diffuse=[0.5, 0.5])),
    ("global_ambient", lambda a: a.update(global_ambient=[-1, 0, 0])),
    ("eye", lambda a: a.update(eye=[0, 0, np.inf])),
])
def test_invalid_input_names_the_field(field, change):
    args = dict(P=[[0, 0, 0]], N=[[0, 0, 1]], T=[[1, 1, 1]], eye=[0, 0, 2],
                light=point_light([0, 0, 4]), material=dict(MAT), global_ambient=GA, model="blinn")
    change(args)
    with pytest.raises(ValueError, match=field.replace(".", r"\.")):
        ref.shade(args.pop("P"), args.pop("N"), args.pop("T"), **args)
