"""Figures: one function per figure, each writing PNG and PDF."""
