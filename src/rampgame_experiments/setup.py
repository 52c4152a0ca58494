from glob import glob

from setuptools import find_packages, setup

package_name = "rampgame_experiments"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={package_name: ["view_page/page.html"]},
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", glob("config/*.yaml")),
        ("share/" + package_name + "/config/stress", glob("config/stress/*.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="rampgame developers",
    maintainer_email="dev@rampgame.invalid",
    description="The experiments of rampgame: sweeps, overrides, the sensitivity study, reports, bag analysis.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
        ],
    },
)
