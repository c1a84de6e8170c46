"""exam_: the Python package (python/mechgen) against the C++ kernels, through `mechgen eval`
(which runs the compiled scalar kernels and prints them with 17 significant digits, so that
parsing them back gives the same doubles): bit for bit on random states, parameters by keyword,
the names from the model table, and its errors. Run by ctest with PYTHONPATH=python,
MECHGEN_KERNEL_PATH=<build>/kernels and MECHGEN_EXECUTABLE=<build>/generator/mechgen."""
import os
import subprocess
import unittest

import numpy as np

import mechgen

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MECHGEN = os.environ["MECHGEN_EXECUTABLE"]


def eval_kernel(model, kernel, inputs, rows, settings=()):
    """`mechgen eval` of a kernel on rows: its outputs (as parsed doubles) and the status column."""
    table = ",".join(inputs) + "\n" + "".join(",".join(repr(float(v)) for v in row) + "\n" for row in rows)
    command = [MECHGEN, "eval", os.path.join(SOURCE, "models", model + ".yaml"), kernel]
    for name, value in settings:
        command += ["--set", "%s=%r" % (name, value)]
    done = subprocess.run(command, input=table, capture_output=True, text=True, cwd=SOURCE)
    lines = done.stdout.strip().split("\n")
    header = lines[0].split(",")
    values = np.array([[float(v) for v in line.split(",")[:-1]] for line in lines[1:]])
    status = [line.split(",")[-1] for line in lines[1:]]
    return header[:-1], values, status


def delta_poses(n, seed):
    rng = np.random.default_rng(seed)
    return rng.uniform([-0.08, -0.08, 0.0], [0.08, 0.08, 0.1], (n, 3))


class AgainstTheCppKernels(unittest.TestCase):
    def test_inverse_kinematics_bit_for_bit(self):
        delta = mechgen.load("prismatic_delta")
        poses = delta_poses(300, 1)
        q, status = delta.inverse_kinematics(poses)
        names, want, want_status = eval_kernel("prismatic_delta", "inverse_kinematics", delta.inverse_kinematics.inputs,
                                               poses)
        self.assertEqual(tuple(names), delta.inverse_kinematics.outputs)
        self.assertEqual(want_status, ["ok"] * len(poses))
        self.assertTrue((status == 0).all())
        self.assertTrue(np.array_equal(q, want), "largest difference %g" % np.max(np.abs(q - want)))

    def test_task_dynamics_and_a_newton_kernel_bit_for_bit(self):
        rng = np.random.default_rng(2)
        delta = mechgen.load("prismatic_delta")
        states = np.hstack([delta_poses(200, 3), rng.uniform(-0.5, 0.5, (200, 6))])
        forces, status = delta.inverse_dynamics_task(states)
        _, want, _ = eval_kernel("prismatic_delta", "inverse_dynamics_task", delta.inverse_dynamics_task.inputs, states)
        self.assertTrue((status == 0).all())
        self.assertTrue(np.array_equal(forces, want))
        capaman = mechgen.load("capaman")
        home = np.array([np.deg2rad(90.0)] * 3)  # crank angles (rad) around the model's home
        cranks = home + rng.uniform(-0.2, 0.2, (100, 3))
        pose, status = capaman.forward_kinematics(cranks)
        _, want, want_status = eval_kernel("capaman", "forward_kinematics", capaman.forward_kinematics.inputs, cranks)
        self.assertEqual(list(status == 0), [s == "ok" for s in want_status])
        ok = status == 0
        self.assertGreater(ok.sum(), 50)
        self.assertTrue(np.array_equal(pose[ok], want[ok]))

    def test_parameters_by_keyword(self):
        delta = mechgen.load("prismatic_delta")
        poses = delta_poses(50, 4)
        q_default, _ = delta.inverse_kinematics(poses)
        q, status = delta.inverse_kinematics(poses, l=0.25, s_B=0.2)
        _, want, _ = eval_kernel("prismatic_delta", "inverse_kinematics", delta.inverse_kinematics.inputs, poses,
                                 [("l", 0.25), ("s_B", 0.2)])
        self.assertTrue((status == 0).all())
        self.assertTrue(np.array_equal(q, want))
        self.assertFalse(np.array_equal(q, q_default))
        self.assertEqual(delta.parameters["l"], 0.218)


class Interface(unittest.TestCase):
    def setUp(self):
        self.delta = mechgen.load("prismatic_delta")

    def test_names_come_from_the_table(self):
        self.assertEqual(self.delta.inverse_kinematics.inputs, ("x", "y", "z"))
        self.assertEqual(self.delta.inverse_kinematics.outputs, ("q1", "q2", "q3"))
        self.assertEqual(list(self.delta.parameters), ["s_B", "s_P", "l", "PQ", "m_cart", "m_link", "m_plat", "g"])
        self.assertIn("forward_dynamics_joint", self.delta.kernels)

    def test_status_names_are_the_librarys(self):
        import ctypes
        status_string = ctypes.CDLL(self.delta.library).mechgen_prismatic_delta_status_string
        status_string.restype = ctypes.c_char_p
        for code in range(-1, 10):
            self.assertEqual(mechgen.STATUS_NAMES.get(code, "unknown"), status_string(code).decode(), code)

    def test_failed_rows_have_a_status_and_no_numbers(self):
        poses = np.array([[0.0, 0.0, 0.03], [0.5, 0.0, 0.03], [0.01, 0.02, 0.04]])
        q, status = self.delta.inverse_kinematics(poses)
        self.assertEqual(list(status), [0, 1, 0])
        self.assertEqual(mechgen.STATUS_NAMES[int(status[1])], "outside_workspace")
        self.assertTrue(np.isnan(q[1]).all())
        self.assertTrue(np.isfinite(q[[0, 2]]).all())
        with self.assertRaisesRegex(mechgen.MechgenError, r"1 of 3 states failed: outside_workspace 1 \(first: row 1\)"):
            self.delta.inverse_kinematics(poses, errors="raise")

    def test_one_row_and_float(self):
        q, status = self.delta.inverse_kinematics([0.0, 0.0, 0.03])
        self.assertEqual((q.shape, status), ((3,), 0))
        q32, status = self.delta.inverse_kinematics(np.array([[0.0, 0.0, 0.03]]), dtype=np.float32)
        self.assertEqual(q32.dtype, np.float32)
        self.assertLess(abs(float(q32[0, 0]) - q[0]), 1e-6)

    def test_bad_calls_raise(self):
        with self.assertRaisesRegex(ValueError, r"rows of 3 inputs \(x y z\), got an array of shape \(2, 2\)"):
            self.delta.inverse_kinematics(np.zeros((2, 2)))
        with self.assertRaisesRegex(TypeError, r"no parameter rod"):
            self.delta.inverse_kinematics(np.zeros((1, 3)), rod=0.2)
        with self.assertRaisesRegex(TypeError, r"dtype"):
            self.delta.inverse_kinematics(np.zeros((1, 3)), dtype=np.int32)
        with self.assertRaisesRegex(mechgen.MechgenError, r"no libmechgen_no_such_model\.so"):
            mechgen.load("no_such_model")


if __name__ == "__main__":
    unittest.main()
