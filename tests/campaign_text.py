"""A small valid campaign as text, for tests to write and break (the conformance suite's)."""

from dem_calib.testing.stages import CAMPAIGN


def write_campaign(folder, text=CAMPAIGN, name="campaign.yaml"):
    path = folder / name
    path.write_text(text)
    return path
