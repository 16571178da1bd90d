"""The report's document model: a flat list of blocks, rendered to Markdown and HTML."""

from dataclasses import dataclass, field
from pathlib import Path


@dataclass
class Heading:
    level: int
    text: str


@dataclass
class Paragraph:
    text: str


@dataclass
class Table:
    header: list
    rows: list
    caption: str = ""
    collapsed: bool = False  # long tables: <details> in both renderings


@dataclass
class Figure:
    name: str
    png: Path
    svg: Path
    caption: str


@dataclass
class Pre:
    text: str


@dataclass
class Document:
    title: str
    blocks: list = field(default_factory=list)

    def add(self, block):
        self.blocks.append(block)
        return block
