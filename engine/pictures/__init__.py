"""Top-down pictures of the field: formation sheets and simulator frames (Pillow)."""
