"""Test-run order (the longest tests start first), the torch tests' one worker, and warm
tournament workers.

The suite runs on pytest-xdist (``addopts`` in pyproject.toml, ``--dist loadgroup``), one worker
more than the cores (``pytest_xdist_auto_num_workers``). Tests go to whichever worker is free,
except the ones that import torch (``TORCH_TESTS``), which all go to one worker. The long tests
start first, so they overlap with the many short ones instead of trailing them. The in-process
tournaments of one test process take the idle workers an earlier one left
(``_warm_tournament_workers``); the results are the same either way.
"""
from __future__ import annotations

import os
import sys

import pytest

# pytest's rewritten test modules are cached beside them (tests/__pycache__, git-ignored) even where
# PYTHONDONTWRITEBYTECODE is set: without the cache each test process rewrites and compiles every
# test module again, about 2.5 s of its collection (robozoo's own modules are byte-compiled by the
# editable install, setup.py)
sys.dont_write_bytecode = False

# the suite's JVMs (real Robocode, javac, the Java bot) live a few seconds each: there the JIT's
# optimizing compiler and the parallel collector cost more CPU than they give back, so they run
# with the client compiler and the serial collector (the bridge and Java-bot tests: 17.1 -> 12.9 and
# 13.4 s of user CPU in two runs, the same results); a JAVA_TOOL_OPTIONS of the caller's own is kept
os.environ.setdefault("JAVA_TOOL_OPTIONS", "-XX:TieredStopAtLevel=1 -XX:+UseSerialGC")

# each takes 1.6 s or more in the suite (measured with --durations; the real-engine battle against
# Robocode's SittingDuck may wait 10 s more at a round start, see CIRCLER in test_robocode_bridge);
# a stable sort keeps the rest in order
LONG_FIRST = (
    "test_examples.py::test_ppo_supersuit_learns_to_beat_sittingduck",
    "test_tournament_e2e.py::test_ray_backend_gives_identical_tables",
    "test_robocode_bridge.py::test_a_robot_jar_and_a_class_folder_play_through_the_bridge",
    "test_robocode_bridge.py::test_a_short_real_engine_battle",
    "test_tournament_e2e.py::test_crashing_slow_and_hanging_plugins_are_disabled_not_fatal",
    "test_tournament_e2e.py::test_example_plugin_package_installs_and_plays",
    "test_replay.py::test_dqn_overlay_replays_the_paper_agent_s_own_battle",
    "test_wheel_bots.py::test_a_wheel_bot_plays_in_its_jail_and_never_in_the_tournament_process",
    "test_ppo_example.py::test_ppo_trains_evaluates_and_writes_its_curve",
    "test_replay.py::test_tournament_record_and_replay_commands",
    "test_dqn_train.py::test_tiny_run_writes_checkpoint_logs_and_plots_then_resumes",
    "test_tournament_e2e.py::test_resume_after_kill_9_gives_the_uninterrupted_table",
    "test_replay.py::test_html_page_draws_the_tick_in_headless_chromium",
    "test_wheel_bots.py::test_a_source_folder_is_built_in_its_sandbox",
    "test_extras.py::test_default_outputs_go_to_runs_not_the_source_tree",
)


def pytest_xdist_auto_num_workers(config) -> int:
    """``-n auto``: one worker more than the cores this process may use. About a sixth of the
    suite's test time is spent waiting (on real Robocode's JVM, Chromium, sandboxed bots' starts
    and hang timeouts, Ray's start), and a third worker fills it: on the 2 cores, 82 and 89 s
    against 88 and 94 s with two (alternating runs of the whole suite)."""
    return len(os.sched_getaffinity(0)) + 1


# the tests that import torch in the test process (found by running each module alone and looking
# for torch in sys.modules after it): one worker runs them all (``--dist loadgroup``), so the
# others never import torch (2.3 s) nor build an optimizer (torch._dynamo, 2 s). No test module
# imports torch at collection; a test left off this list still passes, it only costs its worker
# those 4 s of CPU (and says so in a warning, pytest_runtest_call below)
TORCH_TESTS = (
    "test_dqn_bot.py", "test_dqn_learner.py", "test_dqn_network.py", "test_dqn_tools.py", "test_dqn_train.py",
    "test_examples.py", "test_ppo_example.py",
    "test_env_api.py::test_the_standard_checks_pass_headless", "test_env_api.py::test_supersuit_recipe_runs_across_round_ends",
    "test_env_gym.py::test_checkers_pass", "test_env_gym.py::test_the_frames_wrapper_passes_check_env",
    "test_env_gym.py::test_knowledge_frames_wrapper",
    "test_replay.py::test_tournament_record_and_replay_commands",
    "test_replay.py::test_dqn_overlay_replays_the_paper_agent_s_own_battle",
)
# torch tests left out of the group on purpose: the real-engine battle of the dqn bot against
# Robocode's SittingDuck, whose round start can stand still for 10 s (CIRCLER in
# test_robocode_bridge.py): in the group nobody could take the group's other tests meanwhile, out of
# it the other workers do
TORCH_ELSEWHERE = ("test_robocode_bridge.py::test_a_short_real_engine_battle",)


def _test_name(item) -> str:
    """``test_file.py::test_name`` of a test, without its parameters (how the lists above name it)."""
    return item.nodeid.split("/")[-1].split("[")[0]


@pytest.hookimpl(tryfirst=True)     # before pytest-xdist's own hook reads the groups
def pytest_collection_modifyitems(config, items):
    def rank(item) -> int:
        name = _test_name(item)
        return LONG_FIRST.index(name) if name in LONG_FIRST else len(LONG_FIRST)
    items.sort(key=rank)
    for item in items:
        name = _test_name(item)
        if name in TORCH_TESTS or name.split("::")[0] in TORCH_TESTS:
            item.add_marker(pytest.mark.xdist_group("torch"))


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_call(item):
    """A test outside ``TORCH_TESTS`` that imports torch in a parallel run says so in a warning:
    its worker then pays torch's import, which the group is there to spare."""
    had = "torch" in sys.modules
    yield
    if (not had and "torch" in sys.modules and item.get_closest_marker("xdist_group") is None
            and getattr(item.config.option, "loadgroup", False)         # (a worker of --dist loadgroup)
            and _test_name(item) not in TORCH_ELSEWHERE):
        import warnings
        warnings.warn(pytest.PytestWarning(f"{item.nodeid.split('/')[-1]} imported torch outside the torch "
                                           f"tests' worker: add it to TORCH_TESTS in tests/conftest.py"))


@pytest.fixture(scope="session", autouse=True)
def _warm_tournament_workers():
    """The in-process tournaments of a test process share their idle local workers
    (``robozoo.tournament.runner.warm_workers``): each start costs about half a second of imports.
    A worker is kept for the runs started as it was (the environment among the rest), less
    ``PYTEST_CURRENT_TEST``, which pytest sets to each test's name and no worker reads: with it, no
    test's tournament could take the worker an earlier test left."""
    from robozoo.tournament import runner
    with runner.warm_workers(ignore_env=("PYTEST_CURRENT_TEST",)):
        yield
