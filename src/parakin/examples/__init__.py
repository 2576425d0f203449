"""Seed examples: each numeric example of the reference documents as a registered, computable entry."""

from parakin.examples.registry import SEEDS, SeedExample, agrees, examples, register

__all__ = ["SEEDS", "SeedExample", "agrees", "examples", "register"]
