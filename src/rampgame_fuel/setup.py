from setuptools import find_packages, setup

package_name = "rampgame_fuel"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={package_name: ["data/*.csv", "data/README.md"]},
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools"],
    tests_require=["pytest"],
    zip_safe=True,
    maintainer="rampgame developers",
    maintainer_email="dev@rampgame.invalid",
    description="Fuel as MOVESTAR computes it from US EPA MOVES operating modes: run metrics and the game's eco term.",
    license="Apache-2.0",
)
