from setuptools import find_packages, setup

package_name = "rampgame_wire"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools"],
    tests_require=["pytest"],
    zip_safe=True,
    maintainer="rampgame developers",
    maintainer_email="dev@rampgame.invalid",
    description="The wire contract of rampgame: enum values, topic names, QoS profiles and message conversions.",
    license="Apache-2.0",
)
