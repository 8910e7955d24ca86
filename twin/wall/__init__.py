"""The part's thin wall under the clamp pads (placeholder; filled below)."""
