"""The plant's frame rates in the mission files (`sensors.<name>.rate_hz`, the actuators'
status rates) never exceed the rates msgs/pixelrig.dbc declares for the bus-load tool
(PixelrigRate<Mission> attributes), so ./pixelrig bus load's figure stays an upper bound.
A 10 Hz plant step sends at most one frame per sensor per step."""
from pathlib import Path

import pytest
import yaml

from pixelrig_msgs import database

MISSIONS = Path(__file__).resolve().parents[2] / "config" / "missions"

ATTRIBUTE = {"cubedealps": "PixelrigRateCubeDeAlps", "hexsat": "PixelrigRateHexSat", "pogsat": "PixelrigRatePogSat"}
FRAMES = {  # sensor -> the frames it sends
    "gyro": ["GyroRates"], "faraday_cup": ["FaradayCup"], "magnetometer": ["Magnetometer"],
    "sun_sensor": ["SunSensor"], "solar_array": ["SolarArray"], "gnss": ["GnssPosition", "GnssVelocity"],
}


def dbc_rate(mission, frame):
    msg = database().get_message_by_name(frame)
    attr = msg.dbc.attributes.get(ATTRIBUTE[mission]) if msg.dbc else None
    return float(attr.value) if attr is not None else 0.0


@pytest.mark.parametrize("mission", sorted(ATTRIBUTE))
def test_sensor_rates_fit_the_bus_definition(mission):
    sensors = yaml.safe_load((MISSIONS / f"{mission}.yaml").read_text())["sensors"]
    for name, figures in sensors.items():
        for frame in FRAMES[name]:
            assert figures["rate_hz"] <= dbc_rate(mission, frame), f"{mission}: sensors.{name} vs {frame}"


def test_actuator_status_rates_fit_the_bus_definition():
    m = yaml.safe_load((MISSIONS / "cubedealps.yaml").read_text())
    faces = 2 if m["thruster"]["layout"] == "2F" else 1
    assert faces * m["actuators"]["vat_grid"]["status_rate_hz"] <= dbc_rate("cubedealps", "VatStatus")
    p = yaml.safe_load((MISSIONS / "pogsat.yaml").read_text())
    assert p["actuators"]["hall_thruster"]["status_rate_hz"] <= dbc_rate("pogsat", "HallStatus")
    h = yaml.safe_load((MISSIONS / "hexsat.yaml").read_text())["actuators"]["dups_grid"]
    step_hz = 10.0
    assert (h["max_simultaneous_pixels"] + h["rotating_status_per_step"]) * step_hz <= dbc_rate("hexsat", "DupsStatus")
    battery = yaml.safe_load((MISSIONS / "hexsat.yaml").read_text())["power"]["battery"]
    assert battery["status_rate_hz"] <= dbc_rate("hexsat", "BatteryStatus")
