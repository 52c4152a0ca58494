from glob import glob

from setuptools import find_packages, setup

package_name = "sumo_bridge"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", glob("config/*.yaml")),
    ],
    install_requires=["setuptools"],
    tests_require=["pytest"],
    zip_safe=True,
    maintainer="rampgame developers",
    maintainer_email="dev@rampgame.invalid",
    description="The sumo_bridge node: SUMO via libsumo, simulated radar, deterministic lockstep.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": ["sumo_bridge = sumo_bridge.bridge_node:main"],
    },
)
