"""Helpers of umcvae.train: window sampling, canonicalisation, data and body loading."""
