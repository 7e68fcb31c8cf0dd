"""gran.StructureFactor: a direct numpy sum, direct against gridded, Gaussian velocities,
the transverse shear wave, gran.mda, inputs."""

import MDAnalysis as mda
import numpy as np
import pytest

import gran
import gran.mda
from conftest import shear_wave_frames

ESTIMATES = ["s_par", "s_perp", "s_par_over_T", "s_perp_over_T"]
COLUMNS = ["k", "k_lower", "k_upper", "wave_vectors"] + ESTIMATES + [
    f"{name}_error" for name in ESTIMATES]


def gaussian_frames(frames, n, box, temperature, seed):
    rng = np.random.default_rng(seed)
    for _ in range(frames):
        yield (rng.uniform(0.0, box, size=(n, 2)),
               rng.normal(0.0, np.sqrt(temperature), size=(n, 2)))


def numpy_structure_factor(box, positions, velocities, k_lower, k_upper):
    """One frame's bin means of S_par and S_perp by the sum as written, over every wave
    vector 2 pi n / L of the bin (both k and -k), velocities relative to their mean."""
    v = velocities - velocities.mean(axis=0)
    n_max = int(np.ceil(k_upper * box / (2 * np.pi)))
    n = np.arange(-n_max, n_max + 1)
    kx, ky = np.meshgrid(2 * np.pi * n / box, 2 * np.pi * n / box)
    kx, ky = kx.ravel(), ky.ravel()
    norm = np.hypot(kx, ky)
    keep = (norm >= k_lower * (1 - 1e-9)) & (norm < k_upper * (1 - 1e-9)) & (norm > 0)
    kx, ky, norm = kx[keep], ky[keep], norm[keep]
    phase = np.exp(1j * (np.outer(kx, positions[:, 0]) + np.outer(ky, positions[:, 1])))
    fx, fy = phase @ v[:, 0], phase @ v[:, 1]
    par = np.abs((fx * kx + fy * ky) / norm) ** 2 / len(v)
    perp = np.abs((-fx * ky + fy * kx) / norm) ** 2 / len(v)
    return par.mean(), perp.mean(), keep.sum()


def test_equals_numpy_direct_sum():
    box, frames = 20.0, 3
    sf = gran.StructureFactor(kmax=2.0, method="direct")
    data = list(gaussian_frames(frames, 300, box, 1.0, seed=4))
    for positions, velocities in data:
        sf.compute(box, positions, velocities)
    assert sf.dk == pytest.approx(2 * np.pi / box)
    assert sf.method_used == "direct"
    # Frames with equal wave-vector counts: the bin mean over frames is the mean of the frame
    # means. Only rounding separates the two sums (1e-10 relative of N = 300 terms).
    # [0, dk) holds only k = 0, which is excluded: that bin is left out, as in gran-analyze
    # structure's table, and no bin is empty.
    assert sf.k_lower[0] == pytest.approx(sf.dk) and np.all(sf.wave_vectors > 0)
    assert np.all(np.isfinite(sf.k)) and np.all(np.isfinite(sf.s_par))
    for b in (0, 1, 3, len(sf.k) - 1):
        per_frame = [numpy_structure_factor(box, p, v, sf.k_lower[b], sf.k_upper[b])
                     for p, v in data]
        assert per_frame[0][2] == sf.wave_vectors[b]
        np.testing.assert_allclose(sf.s_par[b], np.mean([f[0] for f in per_frame]), rtol=1e-10)
        np.testing.assert_allclose(sf.s_perp[b], np.mean([f[1] for f in per_frame]), rtol=1e-10)


def test_gridded_equals_direct():
    """The two C++ methods on the same frames: within the 1e-3 relative the gridded method
    promises against the direct sum up to k = 2 pi."""
    box = 24.0
    direct = gran.StructureFactor(method="direct")
    gridded = gran.StructureFactor(method="gridded")
    for positions, velocities in gaussian_frames(2, 600, box, 0.7, seed=9):
        direct.compute([box, box], positions, velocities)
        gridded.compute([box, box], positions, velocities)
    assert gridded.method_used == "gridded"
    for name in COLUMNS[:4]:
        np.testing.assert_allclose(getattr(gridded, name), getattr(direct, name), rtol=1e-12,
                                   equal_nan=True, err_msg=name)
    for name in ESTIMATES:
        np.testing.assert_allclose(getattr(gridded, name), getattr(direct, name), rtol=1e-3,
                                   equal_nan=True, err_msg=name)


def test_gaussian_velocities_give_temperature():
    """S = T (1 - 1/N) at every k for independent velocities (the mean subtracted). Per bin
    S / T is a mean of (wave vectors / 2) x frames independent Exp(1) values per component,
    standard deviation 1 / sqrt(that): chi^2 of all bins below its 99.99 % point
    (Wilson-Hilferty), and the reported block errors equal to those analytic ones within 15 %
    in root mean square (each bin's estimate from 20 blocks scatters by ~16 %, the rms over
    ~80 values by ~2 %)."""
    n, box, temperature, frames = 1000, 40.0, 1.7, 20
    sf = gran.StructureFactor(blocks=frames)
    for positions, velocities in gaussian_frames(frames, n, box, temperature, seed=21):
        sf.compute(box, positions, velocities)
    # T from 2 N F = 40000 squared components: relative standard deviation 0.7 %, 5 of them.
    assert sf.temperature == pytest.approx(temperature, rel=0.035)
    occupied = sf.wave_vectors > 0
    sigma = np.tile(1.0 / np.sqrt(0.5 * sf.wave_vectors[occupied] * frames), 2)
    expected = 1.0 - 1.0 / n
    values = np.concatenate([sf.s_par_over_T[occupied], sf.s_perp_over_T[occupied]])
    errors = np.concatenate([sf.s_par_over_T_error[occupied], sf.s_perp_over_T_error[occupied]])
    chi2 = np.sum(((values - expected) / sigma) ** 2)
    dof = len(values)
    bound = dof * (1 - 2 / (9 * dof) + 3.719 * np.sqrt(2 / (9 * dof))) ** 3
    assert dof > 70
    assert chi2 < bound
    assert np.sqrt(np.mean((errors / sigma) ** 2)) == pytest.approx(1.0, abs=0.15)


def check_shear_wave(s_par, s_perp, n, amplitude, frames):
    """As tests/analysis/test_structure_factor.cpp: in the bin [q, 1.25 q), q = 2 pi / L,
    S_perp = A^2 (N + 1) / 8 with standard deviation A^2 sqrt(2N) / 8 per frame, tested
    within 5 standard deviations of the mean (P = 6e-7); S_par is the random-position noise,
    A^2 / 4 times the mean of F Exp(1) values, between 0.4 and 2 of it (P < 1e-5)."""
    a2 = amplitude ** 2
    expected = a2 * (n + 1) / 8
    sigma = a2 * np.sqrt(2 * n) / 8 / np.sqrt(frames)
    assert abs(s_perp - expected) < 5 * sigma
    assert 0.4 < s_par / (a2 / 4) < 2.0


def test_shear_wave_is_transverse():
    n, box, amplitude, frames = 4096, 64.0, 0.5, 40
    q = 2 * np.pi / box
    sf = gran.StructureFactor(dk=0.25 * q, kmax=2 * q, lab_frame=True)
    for positions, velocities in shear_wave_frames(frames, n, box, amplitude, seed=77):
        sf.compute(box, positions, velocities)
    # The bins below q = 2 pi / L hold no wave vector and are left out: the first is [q, 5q/4).
    assert sf.k_lower[0] == pytest.approx(q, rel=1e-12)
    assert sf.wave_vectors[0] == 4
    check_shear_wave(sf.s_par[0], sf.s_perp[0], n, amplitude, frames)


def test_shear_wave_through_mda():
    n, box, amplitude, frames = 2048, 48.0, 0.5, 30
    q = 2 * np.pi / box
    data = list(shear_wave_frames(frames, n, box, amplitude, seed=78))
    u = mda.Universe.empty(n, trajectory=True, velocities=True)
    coordinates = np.zeros((frames, n, 3), dtype=np.float32)
    velocities = np.zeros((frames, n, 3), dtype=np.float32)
    for f, (p, v) in enumerate(data):
        coordinates[f, :, :2], velocities[f, :, :2] = p, v
    u.load_new(coordinates, velocities=velocities, dimensions=[box, box, box, 90, 90, 90])
    sf = gran.mda.StructureFactor(u.atoms, dk=0.25 * q, kmax=2 * q, lab_frame=True).run()
    assert sf.results.k_lower[0] == pytest.approx(q, rel=1e-12)
    check_shear_wave(sf.results.s_par[0], sf.results.s_perp[0], n, amplitude, frames)
    direct = gran.StructureFactor(dk=0.25 * q, kmax=2 * q, lab_frame=True)
    for f in range(frames):
        direct.compute(box, coordinates[f], velocities[f])
    # The same float32 numbers through both paths.
    for name in COLUMNS:
        np.testing.assert_array_equal(getattr(sf.results, name), getattr(direct, name))


def test_results_are_read_only_and_reset():
    sf = gran.StructureFactor()
    with pytest.raises(RuntimeError, match="no frame computed yet"):
        sf.s_par
    positions, velocities = next(gaussian_frames(1, 50, 10.0, 1.0, seed=1))
    sf.compute(10.0, positions, velocities)
    with pytest.raises(ValueError):
        sf.s_perp[0] = 1.0
    assert sf.n_frames == 1
    sf.reset()
    assert sf.n_frames == 0 and sf.dk is None


@pytest.mark.parametrize("kwargs, message", [
    ({"dk": 0.0}, "dk: expected a positive bin width"),
    ({"kmax": -1.0}, "kmax: expected a positive wave number"),
    ({"method": "fast"}, "method: expected one of auto, direct, gridded"),
    ({"blocks": 0}, "blocks: expected at least 1"),
])
def test_bad_parameters(kwargs, message):
    with pytest.raises(ValueError, match=message):
        gran.StructureFactor(**kwargs)


def test_bad_arrays():
    positions, velocities = next(gaussian_frames(1, 50, 10.0, 1.0, seed=2))
    sf = gran.StructureFactor()
    with pytest.raises(ValueError, match="velocities"):
        sf.compute(10.0, positions, velocities[:-1])
    with pytest.raises(ValueError, match="positions"):
        sf.compute(10.0, positions[:, :1], velocities)
    bad = velocities.copy()
    bad[3, 1] = np.nan
    with pytest.raises(ValueError, match="velocities"):
        sf.compute(10.0, positions, bad)
    with pytest.raises(ValueError, match="box"):
        sf.compute(-1.0, positions, velocities)
    with pytest.raises(ValueError, match="positions: expected at least one particle"):
        sf.compute(10.0, np.zeros((0, 2)), np.zeros((0, 2)))
    assert sf.n_frames == 0
