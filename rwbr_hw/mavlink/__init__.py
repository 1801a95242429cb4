"""The rwbr MAVLink dialect (rwbr.xml) and its generated Python module (rwbr_dialect.py)."""
