"""The refinement stage: the phyxel surface under a result's particles, and its images."""
