"""The Python module against the eva command line on the same inputs.

Run by ctest (label python) with PYTHONPATH=build/python, EVA_BINARY (the
eva executable) and EVA_SOURCE_DIR set.
"""
import csv
import json
import os
import subprocess
import tempfile
import unittest

import numpy as np

import eva

SOURCE = os.environ.get("EVA_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
EVA = os.environ.get("EVA_BINARY", os.path.join(SOURCE, "build", "cli", "eva"))


def data(*parts):
    return os.path.join(SOURCE, *parts)


def run_eva(*args, cwd=None):
    result = subprocess.run([EVA, *args], cwd=cwd, capture_output=True, text=True)
    if result.returncode != 0:
        raise AssertionError(f"eva {' '.join(args)}: exit {result.returncode}\n{result.stderr}")
    return result.stdout


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(v) for v in row] for row in rows[1:]])


class MapTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.tmp.cleanup()

    def test_query_matches_eva_map_query(self):
        path = data("maps", "kr_forest_70.pcd")
        m = eva.load_map(path)
        rng = np.random.default_rng(7)
        spec = m.spec
        hi = spec["origin"] + spec["resolution"] * np.array(spec["dims"])
        points = rng.uniform(spec["origin"], hi, (200, 3))
        points_csv = os.path.join(self.tmp.name, "points.csv")
        np.savetxt(points_csv, points, delimiter=",", header="x,y,z", comments="", fmt="%.17g")
        for interp in ("tricubic", "trilinear"):
            out = run_eva("map", "query", path, "--points", points_csv, "--hessian",
                          "--interp", interp)
            rows = np.array([[float(v) for v in line.split(",")]
                             for line in out.strip().splitlines()[1:]])
            distance, gradient, hessian = m.query(points, hessian=True, interp=interp)
            # The CLI prints 9 significant digits; the field is float32.
            np.testing.assert_allclose(distance, rows[:, 3], rtol=1e-6, atol=1e-7)
            np.testing.assert_allclose(gradient, rows[:, 4:7], rtol=1e-6, atol=1e-7)
            upper = hessian[:, [0, 0, 0, 1, 1, 2], [0, 1, 2, 1, 2, 2]]
            np.testing.assert_allclose(upper, rows[:, 7:13], rtol=1e-6, atol=1e-6)
            np.testing.assert_allclose(hessian, np.transpose(hessian, (0, 2, 1)), atol=1e-9)

    def test_views_are_the_field_without_a_copy(self):
        world, scenario = eva.generate_world("forest", seed=3, density=0.16)
        esdf, occupancy = world.esdf, world.occupancy
        self.assertEqual(esdf.shape, tuple(world.spec["dims"]))
        self.assertEqual(esdf.dtype, np.float32)
        self.assertFalse(esdf.flags.writeable)
        self.assertFalse(esdf.flags.owndata)  # A view of the library's field.
        with self.assertRaises(ValueError):
            esdf[0, 0, 0] = 1.0
        # At a voxel centre the tricubic field is the voxel's value.
        i, j, k = 123, 17, 9
        centre = world.spec["origin"] + (np.array([i, j, k]) + 0.5) * world.spec["resolution"]
        d, _ = world.query(centre[None, :])
        self.assertAlmostEqual(d[0], float(esdf[i, j, k]), places=5)
        # Occupied voxels are those of negative distance.
        self.assertTrue(np.array_equal(occupancy == 1, esdf < 0))
        self.assertEqual(scenario["start"].tolist(), [-19.0, 0.0, 1.0])

    def test_bad_input_raises(self):
        world, _ = eva.generate_world("gap")
        with self.assertRaisesRegex(eva.Error, r"\(N, 3\) array, got shape \(4, 2\)"):
            world.query(np.zeros((4, 2)))
        with self.assertRaisesRegex(eva.Error, "must hold numbers"):
            world.query(np.array([["a", "b", "c"]]))
        with self.assertRaisesRegex(eva.Error, "row 1 is not finite"):
            world.query(np.array([[0, 0, 1], [np.nan, 0, 1]]))
        with self.assertRaisesRegex(eva.Error, "unknown interpolation"):
            world.query(np.zeros((1, 3)), interp="cubic")
        with self.assertRaisesRegex(eva.Error, "no_such_map.pcd"):
            eva.load_map("no_such_map.pcd")
        with self.assertRaisesRegex(eva.Error, "memory"):
            eva.load_map(data("maps", "kr_forest_70.pcd"), resolution=0.01, max_memory_gb=0.01)
        self.assertTrue(issubclass(eva.Error, ValueError))


class FlyTest(unittest.TestCase):
    def test_fly_equals_eva_fly(self):
        with tempfile.TemporaryDirectory() as tmp:
            run_eva("map", "gen", "forest", "--density", "0.16", "--seed", "2", "--out",
                    os.path.join(tmp, "forest.pcd"))
            scenario = os.path.join(tmp, "forest.yaml")
            out = os.path.join(tmp, "flight")
            subprocess.run([EVA, "fly", scenario, "--vehicle", "quadrotor", "--sensing", "range",
                            "--no-easa", "--out", out, "--quiet"], capture_output=True)
            flight = eva.fly(scenario, vehicle={"kind": "quadrotor"}, sensing={"mode": "range"},
                             mpcc={"use_easa": False})
            with open(os.path.join(out, "summary.json")) as f:
                summary = json.load(f)
            # One writer for both; eva fly adds the run's description.
            description = {"map", "map_bounds", "start", "goal", "planner", "profile", "overridden",
                           "use_easa", "sensing", "unknown_is_occupied", "vehicle", "seed"}
            self.assertEqual(set(flight.summary), set(summary) - description)
            timings = ("sim_wall_s", "sensing_ms", "reference_ms", "realtime_factor",
                       "mpcc_solve_ms")
            for key, value in flight.summary.items():
                if key not in timings:
                    self.assertEqual(value, summary[key], key)
            header, rows = read_csv(os.path.join(out, "flight.csv"))
            t = flight.trajectory
            self.assertEqual(len(t), len(rows))
            columns = {name: i for i, name in enumerate(header)}
            np.testing.assert_allclose(t["t"], rows[:, columns["t"]], atol=1e-9)
            for field, names in (("p", "xyz"), ("v", ("vx", "vy", "vz")), ("q", ("qx", "qy", "qz", "qw"))):
                cols = [columns[n] for n in names]
                # flight.csv's precision: 6 significant digits or more.
                np.testing.assert_allclose(t[field], rows[:, cols], rtol=2e-6, atol=2e-6)
            self.assertEqual(len(flight.plans), summary["mpcc_solves"])
            self.assertGreater(len(flight.references), 0)

    def test_unknown_option_lists_the_known_ones(self):
        world, scenario = eva.generate_world("gap")
        with self.assertRaisesRegex(eva.Error, "mpcc.use_eas.*unknown option"):
            eva.fly(world, start=scenario["start"], goal=scenario["goal"], mpcc={"use_eas": False})
        with self.assertRaisesRegex(eva.Error, "start must be finite"):
            eva.fly(world, start=[np.nan, 0, 1], goal=scenario["goal"])
        with self.assertRaisesRegex(eva.Error, "give a scenario file"):
            eva.fly(world)

    def test_plan_reference_reaches_the_goal(self):
        world, scenario = eva.generate_world("forest", density=0.16)
        reference = eva.plan_reference(world, scenario["start"], scenario["goal"])
        np.testing.assert_allclose(reference["guide"][0], scenario["start"], atol=0.1)
        np.testing.assert_allclose(reference["knots"][-1], scenario["goal"], atol=0.3)
        d, _ = world.query(reference["knots"])
        self.assertGreater(d.min(), 0.1)


class PlanLocalTest(unittest.TestCase):
    def test_plan_local_equals_eva_plan_local(self):
        with tempfile.TemporaryDirectory() as tmp:
            run_eva("map", "gen", "forest", "--density", "0.28", "--seed", "4", "--out",
                    os.path.join(tmp, "forest.pcd"))
            scenario = os.path.join(tmp, "forest.yaml")
            world = eva.load_map(scenario)
            reference = eva.plan_reference(world, [-19, 0, 1], [19, 0, 1])
            ref_csv = os.path.join(tmp, "reference.csv")
            np.savetxt(ref_csv, reference["knots"], delimiter=",", header="x,y,z", comments="",
                       fmt="%.17g")
            state = [-17.0, 0.1, 1.0, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0]
            for easa in (True, False):
                with self.subTest(easa=easa):
                    out = os.path.join(tmp, f"plan_{easa}")
                    args = ["plan", "local", "--map", scenario, "--reference", ref_csv, "--state",
                            " ".join(str(x) for x in state), "--out", out]
                    if not easa:
                        args.append("--no-easa")
                    subprocess.run([EVA, *args], capture_output=True)
                    with open(os.path.join(out, "summary.json")) as f:
                        expected = json.load(f)
                    plan = eva.plan_local(world, reference["knots"], state,
                                          mpcc={"use_easa": easa})
                    s = plan["summary"]
                    self.assertEqual(s["status"], expected["status"])
                    self.assertEqual(s["iterations"], expected["iterations"])
                    self.assertAlmostEqual(s["final_cost"], expected["final_cost"], places=9)
                    for name, cost in expected["costs"].items():
                        self.assertAlmostEqual(s["costs"][name], cost, places=9, msg=name)
                    header, rows = read_csv(os.path.join(out, "horizon.csv"))
                    columns = {name: i for i, name in enumerate(header)}
                    np.testing.assert_allclose(plan["p"], rows[:, [columns[c] for c in "xyz"]],
                                               rtol=1e-7, atol=1e-7)
                    np.testing.assert_allclose(plan["theta"], rows[:, columns["theta"]],
                                               rtol=1e-7, atol=1e-7)
            self.assertGreater(plan["p"][-1, 0], state[0] + 2.0)  # It flies forwards.

    def test_bad_states_raise(self):
        world, scenario = eva.generate_world("gap")
        reference = eva.plan_reference(world, scenario["start"], scenario["goal"])
        with self.assertRaisesRegex(eva.Error, "state must be finite"):
            eva.plan_local(world, reference, [np.nan, 0, 1])
        with self.assertRaisesRegex(eva.Error, "3 or 9 numbers"):
            eva.plan_local(world, reference, [0, 0])
        with self.assertRaisesRegex(eva.Error, "outside the map"):
            eva.plan_local(world, reference, [100, 0, 1])
        with self.assertRaisesRegex(eva.Error, "unknown option"):
            eva.plan_local(world, reference, scenario["start"], mpcc={"horizn": 20})


class ReplanTest(unittest.TestCase):
    def test_replan_equals_eva_replan(self):
        flight_dir = data("datasets", "flights", "forest-0.16-seed1")
        scenario = os.path.join(flight_dir, "forest.yaml")
        log = os.path.join(flight_dir, "flight.bag")
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "replan")
            run_eva("replan", "--map", scenario, "--log", log, "--every", "50", "--vehicle",
                    "quadrotor", "--sensing", "range", "--out", out)
            result = eva.replan(scenario, log, every=50, vehicle={"kind": "quadrotor"},
                                sensing={"mode": "range"})
            with open(os.path.join(out, "open_loop.csv")) as f:
                rows = list(csv.DictReader(f))
            self.assertEqual(len(rows), len(result["open_loop"]))
            for row, instant in zip(rows, result["open_loop"]):
                self.assertAlmostEqual(float(row["t"]), instant["t"], places=6)
                self.assertEqual(int(row["ok"]), int(instant["ok"]))
                # open_loop.csv prints 4 decimals.
                for key in ("position_rms_m", "position_max_m", "speed_error_mps"):
                    self.assertAlmostEqual(float(row[key]), instant[key], delta=6e-5, msg=key)
            with open(os.path.join(out, "refly", "summary.json")) as f:
                refly = json.load(f)
            flown = result["closed_loop"]
            for key in ("outcome", "flight_time_s", "mpcc_solves", "replans", "path_length_m"):
                self.assertEqual(flown.summary[key], refly[key], key)
            # eva.fly along the same route is the same flight.
            logged, _ = eva.read_log(log)
            again = eva.fly(scenario, route=logged, vehicle={"kind": "quadrotor"},
                            sensing={"mode": "range"})
            np.testing.assert_array_equal(again.trajectory["p"], flown.trajectory["p"])
        with self.assertRaisesRegex(eva.Error, "route must be 'log' or 'goal'"):
            eva.replan(scenario, log, route="other")


class AblateTest(unittest.TestCase):
    SUITE = """name: tiny
seeds: 2
scenarios:
  - name: small-forest
    generator: {kind: forest, density: 0.3, size: [12, 5, 3]}
    sensing: range
    vehicle: quadrotor
variants:
  - {name: eva}
  - {name: no-easa, config: {mpcc: {use_easa: false}}}
"""

    def test_ablate_equals_eva_ablate(self):
        with tempfile.TemporaryDirectory() as tmp:
            suite = os.path.join(tmp, "suite.yaml")
            with open(suite, "w") as f:
                f.write(self.SUITE)
            run_eva("ablate", suite, "--out", os.path.join(tmp, "cli"))
            result = eva.ablate(suite, out=os.path.join(tmp, "py"), jobs=2)
            timing = {"mpcc_solve_ms_median", "mpcc_solve_ms_p99", "mpcc_solve_ms_max",
                      "sim_wall_s"}

            def deterministic(path):
                with open(path) as f:
                    return [{k: v for k, v in row.items() if k not in timing}
                            for row in csv.DictReader(f)]

            self.assertEqual(deterministic(os.path.join(tmp, "py", "runs.csv")),
                             deterministic(os.path.join(tmp, "cli", "runs.csv")))
            self.assertEqual(len(result["runs"]), 4)
            cli_rows = deterministic(os.path.join(tmp, "cli", "runs.csv"))
            for run, row in zip(result["runs"], cli_rows):
                self.assertEqual(run["outcome"], row["outcome"])
                self.assertAlmostEqual(run["flight_time_s"], float(row["flight_time_s"]), places=3)
            self.assertIn("| small-forest | eva |", result["table"])
            with self.assertRaisesRegex(eva.Error, "already holds results"):
                eva.ablate(suite, out=os.path.join(tmp, "py"))
            with self.assertRaisesRegex(eva.Error, "unknown variant|no variant"):
                eva.ablate(suite, variants=["nope"])


class LogTest(unittest.TestCase):
    LOGS = [
        ("datasets/logs/euroc_V102_groundtruth.csv", ""),
        ("datasets/logs/rotors_waypoint_example.bag", ""),
        ("tests/data/logs/evo_nav2_turtlebot.mcap", ""),
        ("tests/data/logs/evo_tf_example.bag", "/tf:odom.base_link"),
        ("tests/data/logs/motive_pathviewr_example.csv", "device05"),
    ]

    def test_read_log_matches_eva_log_convert(self):
        with tempfile.TemporaryDirectory() as tmp:
            for path, topic in self.LOGS:
                with self.subTest(path=path):
                    converted = os.path.join(tmp, os.path.basename(path) + ".csv")
                    args = ["log", "convert", data(path), converted]
                    if topic:
                        args += ["--topic", topic]
                    run_eva(*args)
                    trajectory, meta = eva.read_log(data(path), topic=topic)
                    header, rows = read_csv(converted)
                    columns = {name: i for i, name in enumerate(header)}
                    self.assertEqual(len(trajectory), len(rows))
                    np.testing.assert_allclose(trajectory["t"], rows[:, columns["t"]], atol=1e-6)
                    np.testing.assert_allclose(trajectory["p"], rows[:, [columns[c] for c in "xyz"]],
                                               rtol=1e-6, atol=1e-6)
                    self.assertEqual(meta["rows"] - meta["duplicate_stamps"], len(trajectory))

    def test_px4_estimates_marked_invalid_are_left_out_unless_kept(self):
        # The shipped PX4 flight had no horizontal fix: xy_valid is false in
        # all 678 samples of its vehicle_local_position.
        ulog = data("tests/data/logs/px4_sample.ulg")
        with self.assertRaisesRegex(eva.Error, "px4_sample.ulg: .*xy_valid false in 678"):
            eva.read_log(ulog)
        with tempfile.TemporaryDirectory() as tmp:
            converted = os.path.join(tmp, "px4.csv")
            run_eva("log", "convert", ulog, converted, "--keep-invalid")
            trajectory, meta = eva.read_log(ulog, keep_invalid=True)
            header, rows = read_csv(converted)
            self.assertEqual(len(trajectory), 678)
            self.assertEqual(len(rows), 678)
            np.testing.assert_allclose(trajectory["p"],
                                       rows[:, [header.index(c) for c in "xyz"]], atol=1e-6)
            self.assertEqual(meta["invalid_samples"], 0)
            self.assertEqual(meta["estimator_resets"], [])

    def test_write_then_read_and_compare_against_eva_compare(self):
        euroc = data("datasets/logs/euroc_V102_groundtruth.csv")
        ref, _ = eva.read_log(euroc)
        est = ref.copy()
        angle = 0.3
        rotation = np.array([[np.cos(angle), -np.sin(angle), 0], [np.sin(angle), np.cos(angle), 0],
                             [0, 0, 1]])
        est["p"] = est["p"] @ rotation.T + np.array([1.0, -2.0, 0.5])
        est["p"] += np.random.default_rng(3).normal(0, 0.01, est["p"].shape)
        with tempfile.TemporaryDirectory() as tmp:
            est_path = os.path.join(tmp, "est.tum")
            eva.write_log(est, est_path)
            with self.assertRaisesRegex(eva.Error, "exists"):
                eva.write_log(est, est_path)
            est_back, meta = eva.read_log(est_path)
            self.assertEqual(meta["format"], "tum")
            result = eva.compare(ref, est_back, align="se3")
            out = os.path.join(tmp, "cmp")
            run_eva("compare", euroc, est_path, "--align", "se3", "--out", out)
            with open(os.path.join(out, "compare.json")) as f:
                expected = json.load(f)
            self.assertEqual(result["matched"], expected["association"]["matched"])
            for key in ("rmse", "mean", "median", "std", "min", "max"):
                self.assertAlmostEqual(result["position_error_m"][key],
                                       expected["position_error_m"][key], places=9, msg=key)
            np.testing.assert_allclose(result["rotation"], expected["alignment"]["rotation"],
                                       atol=1e-12)
            # The per-pair errors are the statistics' sample, and the noise's size.
            self.assertAlmostEqual(np.sqrt(np.mean(result["errors"] ** 2)),
                                   result["position_error_m"]["rmse"], places=12)
            self.assertLess(result["position_error_m"]["rmse"], 0.03)

    def test_log_info_is_what_eva_log_info_prints(self):
        logs = [path for path, _ in self.LOGS] + ["tests/data/logs/px4_sample.ulg",
                                                  "tests/data/logs/evo_tf_example"]
        for path in logs:
            with self.subTest(path=path):
                info = eva.log_info(data(path))
                self.assertEqual(info, json.loads(run_eva("log", "info", data(path), "--json")))
                self.assertGreater(len(info["topics"]), 0)
        with self.assertRaisesRegex(eva.Error, "no_such.ulg"):
            eva.log_info("no_such.ulg")

    def test_read_log_skips_bad_rows_as_the_cli(self):
        with tempfile.TemporaryDirectory() as tmp:
            with open(data("tests/data/logs/evo_nav2_turtlebot.mcap"), "rb") as f:
                head = f.read(180000)
            cut = os.path.join(tmp, "cut.mcap")
            with open(cut, "wb") as f:
                f.write(head)
            with self.assertRaisesRegex(eva.Error, "cut.mcap: truncated MCAP file"):
                eva.read_log(cut, topic="/odom")
            trajectory, meta = eva.read_log(cut, topic="/odom", skip_bad_rows=True)
            self.assertEqual(meta["bad_rows"], 1)
            self.assertIn("cut short in the chunk", meta["bad_row_messages"][0])
            converted = os.path.join(tmp, "cut.csv")
            run_eva("log", "convert", cut, converted, "--topic", "/odom", "--skip-bad-rows")
            _, rows = read_csv(converted)
            self.assertEqual(len(trajectory), len(rows))
            self.assertGreater(len(trajectory), 1000)

    def test_bad_trajectories_raise(self):
        with self.assertRaisesRegex(eva.Error, "times must increase"):
            eva.compare(np.array([[0, 0, 0, 0], [0, 1, 0, 0]]), np.array([[0, 0, 0, 0], [1, 1, 0, 0]]))
        with self.assertRaisesRegex(eva.Error, "structured array or an \\(N, 4\\)"):
            eva.compare(np.zeros((3, 3)), np.zeros((3, 3)))
        with self.assertRaisesRegex(eva.Error, "no_such.ulg"):
            eva.read_log("no_such.ulg")


TIMINGS = ("sim_wall_s", "sensing_ms", "reference_ms", "realtime_factor", "mpcc_solve_ms",
           "solve_ms", "time_ms", "total_ms", "load_ms", "read_ms", "voxelize_ms", "inflate_ms",
           "esdf_ms")


def without_timings(value):
    """A summary's object without its wall times, which differ between runs."""
    if isinstance(value, dict):
        return {k: without_timings(v) for k, v in value.items() if k not in TIMINGS}
    if isinstance(value, list):
        return [without_timings(v) for v in value]
    return value


class MapOrFileTest(unittest.TestCase):
    """Every function that takes a map gives, for a Map, what it gives for the file the Map
    was loaded from with the same options (the summaries equal to the bit), with the default
    inflation and another."""

    CORRIDOR = data("datasets", "fidelity", "corridor.pcd")
    PILLAR = data("datasets", "fidelity", "pillar.yaml")
    START, GOAL = [-10.0, 0.0, 1.0], [10.0, 0.0, 1.0]

    def assert_same_flight(self, a, b):
        self.assertEqual(without_timings(a.summary), without_timings(b.summary))
        np.testing.assert_array_equal(a.trajectory["p"], b.trajectory["p"])
        np.testing.assert_array_equal(a.trajectory["v"], b.trajectory["v"])

    def test_fly(self):
        for inflate in (None, 0.2):
            with self.subTest(inflate=inflate):
                kw = {} if inflate is None else {"inflate": inflate}
                # Loaded for the flight, a file's grid holds the start and goal with the
                # margin: the Map holds them as well (contain).
                world = eva.load_map(self.CORRIDOR, contain=np.array([self.START, self.GOAL]),
                                     inflate=0.1 if inflate is None else inflate)
                self.assertEqual(world.inflation_radius, 0.1 if inflate is None else inflate)
                by_file = eva.fly(self.CORRIDOR, start=self.START, goal=self.GOAL, **kw)
                by_map = eva.fly(world, start=self.START, goal=self.GOAL)
                self.assert_same_flight(by_file, by_map)
                self.assertEqual(by_file.summary["outcome"], "goal")
                scenario_map = eva.load_map(self.PILLAR, **kw)
                self.assert_same_flight(eva.fly(self.PILLAR, **kw),
                                        eva.fly(scenario_map, start=[-10, 0, 1], goal=[10, 0, 1]))
        # A larger inflation keeps the vehicle farther from the walls: the inflation is used.
        a = eva.fly(self.CORRIDOR, start=self.START, goal=self.GOAL)
        b = eva.fly(self.CORRIDOR, start=self.START, goal=self.GOAL, inflate=0.2)
        self.assertNotEqual(a.summary["min_clearance_m"], b.summary["min_clearance_m"])

    def test_the_cli_flies_the_map_as_python_does(self):
        # The case: a Map loaded with load_map's default inflation flew with it twice.
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "fly")
            run_eva("fly", "--map", self.CORRIDOR, "--start", *map(str, self.START), "--goal",
                    *map(str, self.GOAL), "--quiet", "--out", out)
            with open(os.path.join(out, "summary.json")) as f:
                cli = json.load(f)
        world = eva.load_map(self.CORRIDOR, contain=np.array([self.START, self.GOAL]))
        flight = eva.fly(world, start=self.START, goal=self.GOAL)
        self.assertEqual(without_timings(flight.summary),
                         without_timings({k: cli[k] for k in flight.summary}))
        # A generated world flies as its scenario file does.
        with tempfile.TemporaryDirectory() as tmp:
            run_eva("map", "gen", "gap", "--out", os.path.join(tmp, "gap.pcd"))
            from_file = eva.fly(os.path.join(tmp, "gap.yaml"))
        world, scenario = eva.generate_world("gap")
        self.assert_same_flight(from_file,
                                eva.fly(world, start=scenario["start"], goal=scenario["goal"]))

    def test_plan_reference_and_plan_local(self):
        state = [-9.0, 0.05, 1.0, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0]
        for inflate in (None, 0.2):
            with self.subTest(inflate=inflate):
                kw = {} if inflate is None else {"inflate": inflate}
                world = eva.load_map(self.PILLAR, **kw)
                ref_file = eva.plan_reference(self.PILLAR, self.START, self.GOAL, **kw)
                ref_map = eva.plan_reference(world, self.START, self.GOAL)
                self.assertEqual(without_timings(ref_file["summary"]),
                                 without_timings(ref_map["summary"]))
                np.testing.assert_array_equal(ref_file["knots"], ref_map["knots"])
                plan_file = eva.plan_local(self.PILLAR, ref_map, state, **kw)
                plan_map = eva.plan_local(world, ref_map, state)
                self.assertEqual(without_timings(plan_file["summary"]),
                                 without_timings(plan_map["summary"]))
                np.testing.assert_array_equal(plan_file["p"], plan_map["p"])
        thin = eva.plan_reference(self.PILLAR, self.START, self.GOAL)
        thick = eva.plan_reference(self.PILLAR, self.START, self.GOAL, inflate=0.3)
        self.assertGreater(thin["summary"]["reference"]["min_clearance_m"],
                           thick["summary"]["reference"]["min_clearance_m"])

    def test_replan(self):
        flight_dir = data("datasets", "flights", "forest-0.16-seed1")
        scenario = os.path.join(flight_dir, "forest.yaml")
        log = os.path.join(flight_dir, "flight.bag")
        for inflate in (None, 0.2):
            with self.subTest(inflate=inflate):
                kw = {} if inflate is None else {"inflate": inflate}
                by_file = eva.replan(scenario, log, every=100, **kw)
                by_map = eva.replan(eva.load_map(scenario, **kw), log, every=100)
                self.assertEqual(without_timings(by_file["summary"]),
                                 without_timings(by_map["summary"]))
                self.assert_same_flight(by_file["closed_loop"], by_map["closed_loop"])

    def test_a_map_refuses_another_inflation(self):
        world = eva.load_map(self.PILLAR, inflate=0.2)
        with self.assertRaisesRegex(eva.Error, "loaded with inflate=0.2"):
            eva.fly(world, start=self.START, goal=self.GOAL, inflate=0.1)
        self.assertFalse(np.array_equal(world.occupancy, world.true_occupancy))
        self.assertGreater(world.occupancy.sum(), world.true_occupancy.sum())


if __name__ == "__main__":
    unittest.main()
