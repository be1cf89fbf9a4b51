"""Rerun replay of logged episodes (foot rings, FCP, EE goals); built on tawbc_data.

Empty until the visualisation issue lands: nothing here is a stand-in.
"""
