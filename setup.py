"""The build: the robozoo import package mapped onto the repository's rooms.

The repository keeps ``arena/``, ``bots/``, ``agents/`` and ``tournament/`` at its top level;
they install as ``robozoo.arena``, ``robozoo.bots``, ``robozoo.agents`` and ``robozoo.tournament``
beside ``robozoo/__init__.py``, and nothing else lands at the top of site-packages.
(Everything else about the distribution is in ``pyproject.toml``.)
"""
from setuptools import find_packages, setup

ROOMS = ("arena", "bots", "agents", "tournament")

package_dir = {"robozoo": "robozoo"}
packages = ["robozoo"]
for room in ROOMS:
    package_dir[f"robozoo.{room}"] = room
    packages += [f"robozoo.{room}"] + [f"robozoo.{room}.{sub}" for sub in find_packages(room)]

setup(packages=packages, package_dir=package_dir)
