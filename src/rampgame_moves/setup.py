from glob import glob

from setuptools import find_packages, setup

package_name = "rampgame_moves"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/data", glob("data/*")),
    ],
    install_requires=["setuptools"],
    tests_require=["pytest"],
    zip_safe=True,
    maintainer="rampgame developers",
    maintainer_email="dev@rampgame.invalid",
    description="US EPA MOVES operating-mode fuel rates (MOVESTAR tables): run metrics and the game's eco term.",
    license="Apache-2.0",
)
