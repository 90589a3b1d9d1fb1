#!/usr/bin/env python3
"""The arithmetic of headroom_table.py on cases worked by hand."""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import headroom_table  # noqa: E402


class HeadroomTableTest(unittest.TestCase):
    def test_a_baseline_with_equal_shares_sits_on_its_floor(self):
        # V1 = C1 = 1 and R_V = R_C = 1: the prefix holds half of both, so V C = 4 is the
        # floor (1 + 1)^2.
        t = headroom_table.table(1.0, 1.0, {"a": (2.0, 2.0)}, "a", {"a": 2.0})
        self.assertAlmostEqual(t["baseline_over_floor"], 1.0)
        self.assertAlmostEqual(t["methods"]["a"]["prefix_share_of_V"], 0.5)
        self.assertAlmostEqual(t["methods"]["a"]["ceiling_over_this_method"], 4.0)
        # Half of V C = 4 is 2: the continuation product must fall to (sqrt 2 - 1)^2.
        self.assertAlmostEqual(t["needed_gain"]["2x a"], 1.0 / (math.sqrt(2.0) - 1.0) ** 2)

    def test_unequal_shares_leave_room_above_the_floor(self):
        # R_V = 3, R_C = 1/3: V C = 4 * (4/3) = 16/3 against the floor (1 + 1)^2 = 4.
        t = headroom_table.table(1.0, 1.0, {"a": (4.0, 4.0 / 3.0)}, "a", {})
        self.assertAlmostEqual(t["baseline_over_floor"], 4.0 / 3.0)

    def test_a_goal_beyond_the_prefix_is_out_of_reach(self):
        # 6x of V C = 4 is below V1 C1 = 1: no continuation reaches it.
        t = headroom_table.table(1.0, 1.0, {"a": (2.0, 2.0)}, "a", {"a": 6.0})
        self.assertEqual(t["needed_gain"]["6x a"], math.inf)

    def test_the_range_widens_near_a_goals_limit(self):
        # 3x of V C = 4 leaves sqrt(4/3) - 1 = 0.155 above sqrt(V1 C1): moving V1 by 0.02
        # moves the needed product by about 13 %, while the 2x goal moves by about 5 %.
        t = headroom_table.table(1.0, 1.0, {"a": (2.0, 2.0)}, "a", {"a": 3.0}, 0.01)
        low, high = t["needed_gain_range"]["3x a"]
        self.assertLess(low, t["needed_gain"]["3x a"])
        self.assertGreater(high, t["needed_gain"]["3x a"])
        self.assertGreater(high / low, 1.2)
        t2 = headroom_table.table(1.0, 1.0, {"a": (2.0, 2.0)}, "a", {"a": 2.0}, 0.01)
        low2, high2 = t2["needed_gain_range"]["2x a"]
        self.assertLess(high2 / low2, high / low)

    def test_a_method_below_the_prefix_is_an_error(self):
        with self.assertRaises(ValueError):
            headroom_table.table(1.0, 1.0, {"a": (0.5, 2.0)}, "a", {})

    def test_a_method_with_a_better_continuation_shows_its_gain(self):
        t = headroom_table.table(1.0, 1.0, {"a": (3.0, 3.0), "b": (2.0, 3.0)}, "a", {})
        self.assertAlmostEqual(t["methods"]["b"]["continuation_gain_over_baseline"], 2.0)


if __name__ == "__main__":
    unittest.main()
