from glob import glob

from setuptools import find_packages, setup

package_name = "rampgame_bringup"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/launch", glob("launch/*.launch.py")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="rampgame developers",
    maintainer_email="dev@rampgame.invalid",
    description="How rampgame starts: the rampgame command (a parser over each package's subcommands), the launch.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "rampgame = rampgame_bringup.cli:main",
        ],
    },
)
