from setuptools import find_packages, setup

package_name = "rampgame_run"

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
    description="One run of rampgame, in direct mode or as the ROS graph: its configuration, start and files.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "composed_graph = rampgame_run.composed:main",
        ],
    },
)
