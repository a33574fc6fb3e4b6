"""hom: two walking droplets launched at each other, on NVIDIA Warp."""
