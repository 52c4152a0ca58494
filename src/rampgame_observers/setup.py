from setuptools import find_packages, setup

package_name = "rampgame_observers"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="rampgame developers",
    maintainer_email="dev@rampgame.invalid",
    description="The observer nodes of rampgame: bag recorder, game markers, dashboard, teleop.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "run_recorder = rampgame_observers.recorder_node:main",
            "teleop = rampgame_observers.teleop_node:main",
            "game_markers = rampgame_observers.markers_node:main",
            "run_dashboard = rampgame_observers.dashboard:main",
        ],
    },
)
