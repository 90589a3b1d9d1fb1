"""Unit tests of block_compare.py (plain Python, no Blender): the comparison must pass
images that differ only by noise and fail a bias the noise cannot explain."""

import os
import random
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import block_compare  # noqa: E402


def noisy_image(rng, size, value, noise, bias_block=None, bias=1.0, block=8):
    rows = []
    for y in range(size):
        row = []
        for x in range(size):
            v = value * (1 + 0.5 * x / size)
            if bias_block and (x // block, y // block) == bias_block:
                v *= bias
            n = v + rng.gauss(0.0, noise)
            row.append((n, n, n))
        rows.append(row)
    return rows


class StudentT(unittest.TestCase):
    def test_known_values(self):
        # Two-sided tail probabilities of Student's t (tables): t = 2.228 at 10 dof and
        # t = 12.706 at 1 dof are the 5 % points; t = 2.576 at many dof approaches the
        # normal 1 % point.
        self.assertAlmostEqual(block_compare.two_sided_t_p(2.228, 10), 0.05, places=3)
        self.assertAlmostEqual(block_compare.two_sided_t_p(12.706, 1), 0.05, places=3)
        self.assertAlmostEqual(block_compare.two_sided_t_p(2.576, 1e6), 0.01, places=3)
        self.assertEqual(block_compare.two_sided_t_p(0.0, 5), 1.0)

    def test_sidak(self):
        level = block_compare.sidak_level(0.01, 64)
        self.assertAlmostEqual(1 - (1 - level) ** 64, 0.01, places=12)


class Compare(unittest.TestCase):
    def sets(self, seed, bias_block=None, bias=1.0):
        rng = random.Random(seed)
        a = [noisy_image(rng, 32, 1.0, 0.2) for _ in range(6)]
        b = [noisy_image(rng, 32, 1.0, 0.2, bias_block, bias) for _ in range(6)]
        return a, b

    def test_noise_alone_agrees(self):
        # alpha = 0.01 over the whole case: of 20 independent cases at most a few may fail
        # by chance; more means the tolerance is not derived from the noise correctly.
        fails = sum(not block_compare.compare(*self.sets(s))["passed"] for s in range(20))
        self.assertLessEqual(fails, 2)

    def test_a_biased_block_is_found(self):
        result = block_compare.compare(*self.sets(1, (2, 1), 1.05))
        self.assertFalse(result["passed"])
        self.assertEqual([f["block"] for f in result["failures"]], [[2, 1]])
        self.assertAlmostEqual(result["failures"][0]["ratio"], 1 / 1.05, delta=0.01)

    def test_a_small_bias_everywhere_is_found_in_the_image_mean(self):
        # 2.5 % higher in every pixel, with noise that hides it in each block (a block's
        # standard error is about 1.2 %, so the bias is 2 of them where the Sidak level asks
        # for 3.4), but not in the mean over all 16 blocks (6 standard errors).
        rng = random.Random(3)
        a = [noisy_image(rng, 32, 1.0, 0.3) for _ in range(6)]
        b = [noisy_image(rng, 32, 1.025, 0.3) for _ in range(6)]
        result = block_compare.compare(a, b)
        self.assertEqual([f["block"] for f in result["failures"]], ["image"])

    def test_a_bias_below_the_floor_is_accepted(self):
        # 0.3 % is resolved by these samples only with a large floor-free test; the 1 % floor
        # accepts it.
        result = block_compare.compare(*self.sets(2, (0, 0), 1.003), floor=0.01)
        self.assertTrue(result["passed"])

    def test_zero_blocks_agree_and_zero_against_light_fails(self):
        black = [[(0.0, 0.0, 0.0)] * 8 for _ in range(8)]
        self.assertTrue(block_compare.compare([black, black], [black, black])["passed"])
        lit = [[(1.0, 1.0, 1.0)] * 8 for _ in range(8)]
        self.assertFalse(block_compare.compare([black, black], [lit, lit])["passed"])

    def test_needs_two_images(self):
        with self.assertRaises(ValueError):
            block_compare.compare([[[(1, 1, 1)]]], [[[(1, 1, 1)]], [[(1, 1, 1)]]])


if __name__ == "__main__":
    unittest.main()
