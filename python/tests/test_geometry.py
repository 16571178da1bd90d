"""Periodic images of the pictures and the small fits: analytic cases."""

import math
import unittest

import _paths  # noqa: F401
import numpy as np

from granmod_study.figures.pictures import disk_images, segment_images, window_fraction
from granmod_study.fits import decay_length, fourier_2theta, slope_through_origin
from granmod_study.results import mean_se

H = np.array([[10.0, 3.0], [0.0, 8.0]])  # tilted cell, a = (10, 0), b = (3, 8)


def clipped_length(h, p0, p1, samples=4001):
    """Length of the segment p0 -> p1 inside the cell h [0,1)^2 (by sampling)."""
    t = np.linspace(0, 1, samples)
    pts = p0[None, :] + t[:, None] * (p1 - p0)[None, :]
    s = pts @ np.linalg.inv(h).T
    inside = np.all((s >= 0) & (s < 1), axis=1)
    return np.linalg.norm(p1 - p0) * np.count_nonzero(inside) / samples


class PeriodicImagesTest(unittest.TestCase):
    def test_segment_inside_has_one_image(self):
        idx, p0, p1 = segment_images(H, np.array([[5.0, 4.0]]), np.array([[1.0, 0.5]]))
        self.assertEqual(len(idx), 1)
        np.testing.assert_allclose(p1[0] - p0[0], [1.0, 0.5])

    def test_images_cover_the_segment_once(self):
        rng = np.random.default_rng(3)
        starts = rng.random((200, 2)) @ H.T
        vecs = rng.normal(scale=1.5, size=(200, 2))
        idx, p0, p1 = segment_images(H, starts, vecs)
        for k in range(len(starts)):
            pieces = np.nonzero(idx == k)[0]
            self.assertGreaterEqual(len(pieces), 1)
            # Every image is the segment translated by a lattice vector h n.
            for j in pieces:
                np.testing.assert_allclose(p1[j] - p0[j], vecs[k], atol=1e-12)
                n = np.linalg.solve(H, p0[j] - starts[k])
                np.testing.assert_allclose(n, np.round(n), atol=1e-9)
            # Their parts inside the cell add up to the whole length.
            inside = sum(clipped_length(H, p0[j], p1[j]) for j in pieces)
            self.assertAlmostEqual(inside, np.linalg.norm(vecs[k]), delta=2e-3 * 3)

    def test_crossing_segment_is_drawn_on_both_sides(self):
        # From near the right edge across it: one piece on the right, one on the left.
        start = np.array([[9.8 + 3.0 * 0.5, 4.0]])
        idx, p0, p1 = segment_images(H, start, np.array([[1.0, 0.0]]))
        self.assertEqual(len(idx), 2)
        self.assertEqual(sorted(np.round(p0[:, 0] - start[0, 0], 9)), [-10.0, 0.0])

    def test_disk_images(self):
        x = np.array([[5.0, 4.0], [0.2, 0.1], [6.0, 0.3]])
        r = np.array([0.5, 0.5, 0.5])
        centres, radii, index = disk_images(H, x, r)
        counts = np.bincount(index, minlength=3)
        self.assertEqual(list(counts), [1, 4, 2])  # inside, at a corner, at an edge
        for c, k in zip(centres, index):
            n = np.linalg.solve(H, c - x[k])
            np.testing.assert_allclose(n, np.round(n), atol=1e-9)
        np.testing.assert_allclose(radii, r[index])

    def test_window_keeps_exactly_what_meets_it(self):
        rng = np.random.default_rng(5)
        x = rng.random((500, 2)) @ H.T
        r = np.full(500, 0.3)
        f = 0.5
        centres, _, index = disk_images(H, x, r, f)
        s = centres @ np.linalg.inv(H).T
        reach = 0.3 * np.linalg.norm(np.linalg.inv(H), axis=1)
        self.assertTrue(np.all((s > -reach) & (s < f + reach)))
        # A disk well inside the window always has its image drawn; one far outside never.
        sx = x @ np.linalg.inv(H).T
        inner = np.all((sx > 0.05) & (sx < f - 0.05), axis=1)
        outer = np.all((sx > f + 0.1) & (sx < 0.9), axis=1)
        self.assertTrue(set(np.nonzero(inner)[0]) <= set(index))
        self.assertFalse(set(np.nonzero(outer)[0]) & set(index))
        self.assertEqual(window_fraction(100), 1.0)
        self.assertAlmostEqual(window_fraction(50000) ** 2 * 50000, 2500)


class FitsTest(unittest.TestCase):
    def test_slope_through_origin(self):
        x = np.cos(2 * np.linspace(0, math.pi, 18, endpoint=False))
        s, r2 = slope_through_origin(x, -0.4 * x)
        self.assertAlmostEqual(s, -0.4)
        self.assertAlmostEqual(r2, 1.0)
        _, r2 = slope_through_origin(x, np.sin(2 * np.linspace(0, math.pi, 18, endpoint=False)))
        self.assertLess(r2, 0.1)

    def test_decay_length(self):
        m = np.arange(4.0)
        xi, a = decay_length(m, 0.3 * np.exp(-m / 1.7))
        self.assertAlmostEqual(xi, 1.7)
        self.assertAlmostEqual(a, 0.3)
        self.assertEqual(decay_length(m, np.full(4, 0.1))[0], math.inf)
        self.assertIsNone(decay_length(m[:1], [0.1]))

    def test_fourier_2theta(self):
        th = np.linspace(0, math.pi, 18, endpoint=False)
        c0, amp = fourier_2theta(th, 0.2 + 0.05 * np.cos(2 * th) - 0.12 * np.sin(2 * th))
        self.assertAlmostEqual(c0, 0.2)
        self.assertAlmostEqual(amp, 0.13)

    def test_mean_se(self):
        self.assertEqual(mean_se([2.0]), (2.0, 0.0))
        m, se = mean_se([1.0, 2.0, 3.0])
        self.assertAlmostEqual(m, 2.0)
        self.assertAlmostEqual(se, 1.0 / math.sqrt(3))


if __name__ == "__main__":
    unittest.main()
