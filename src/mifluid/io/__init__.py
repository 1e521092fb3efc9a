"""The file formats: the trajectory layout (one writer, one reader) and atomic writing."""
