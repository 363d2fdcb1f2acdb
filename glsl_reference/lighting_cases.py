"""Shared inputs and the tolerance law for the lighting tests (see docs/lighting.md)."""
import numpy as np

EPS32 = 2.0 ** -23


def light(position=(3.0, 2.0, 1.0), *, kc=1.0, kl=0.05, kq=0.01, directional=False,
          ambient=(0.1, 0.08, 0.06), color=(1.0, 0.9, 0.8)):
    return dict(position=list(position), ambient=list(ambient), color=list(color),
                kc=kc, kl=kl, kq=kq, directional=directional)


def material(shininess=50.0, *, emissive=(0.02, 0.01, 0.0), ambient=(0.3, 0.3, 0.35),
             diffuse=(0.8, 0.7, 0.6), specular=(0.9, 0.9, 1.0)):
    return dict(emissive=list(emissive), ambient=list(ambient), diffuse=list(diffuse),
                specular=list(specular), shininess=shininess)


GLOBAL_AMBIENT = [0.1, 0.1, 0.12]


def random_samples(n, scale, seed):
    """Points in a ball of radius `scale`, random normals, colours in [0, 1]."""
    rng = np.random.default_rng(seed)
    P = rng.uniform(-scale, scale, size=(n, 3))
    N = rng.normal(size=(n, 3)) * rng.uniform(0.1, 10.0, size=(n, 1))  # unnormalised on purpose
    T = rng.random((n, 3))
    return P, N, T


def geometry(P, N, eye, lgt, model):
    """N.L and x (the specular cosine) computed independently, for the border allowance."""
    if lgt["directional"]:
        L = np.broadcast_to(np.asarray(lgt["position"], float) / np.linalg.norm(lgt["position"]), P.shape)
    else:
        D = np.asarray(lgt["position"], float) - P
        L = D / np.linalg.norm(D, axis=1, keepdims=True)
    V = np.asarray(eye, float) - P
    V = V / np.linalg.norm(V, axis=1, keepdims=True)
    Nu = N / np.linalg.norm(N, axis=1, keepdims=True)
    ndl = np.sum(Nu * L, axis=1)
    if model == "phong":
        x = np.sum((2 * ndl[:, None] * Nu - L) * V, axis=1)
    else:
        H = L + V
        x = np.sum(Nu * H, axis=1) / np.linalg.norm(H, axis=1)
    return ndl, x


def tolerance(ref, specular, shininess):
    """|gpu - ref| <= 1e-5 + 4 eps |ref| + 16 max(alpha, 1) eps |specular term|, per channel."""
    return 1e-5 + 4 * EPS32 * np.abs(ref) + 16 * max(shininess, 1.0) * EPS32 * np.abs(specular)


def border_allowance(P, N, T, eye, lgt, mat, model, band=1e-4):
    """Extra slack where N.L or x is within `band` of 0: either branch may be taken there."""
    ndl, x = geometry(P, N, eye, lgt, model)
    if lgt["directional"]:
        att = np.ones(len(P))
    else:
        d = np.linalg.norm(np.asarray(lgt["position"], float) - P, axis=1)
        att = 1.0 / (lgt["kc"] + lgt["kl"] * d + lgt["kq"] * d * d)
    ms_lc = np.asarray(mat["specular"]) * np.asarray(lgt["color"])
    md_lc = np.asarray(mat["diffuse"]) * np.asarray(lgt["color"])
    near = (np.abs(ndl) < band) | (np.abs(x) < band)
    spec_if_lit = np.abs(x) ** mat["shininess"]
    extra = att[:, None] * (ms_lc * spec_if_lit[:, None] + md_lc * T * np.abs(ndl)[:, None])
    return np.where(near[:, None], extra, 0.0), near
