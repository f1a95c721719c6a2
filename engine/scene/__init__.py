"""Synthetic camera images of the field through the Nao camera model."""
