"""``python -m nolds_sc`` runs the command-line interface."""
from .cli import main_entry

main_entry()
