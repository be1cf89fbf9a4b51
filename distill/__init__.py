"""Distillation of the TA-WBC student (terrain-gated KL, offline and DAgger); built on tawbc_data.

Empty until the distillation issue lands: nothing here is a stand-in.
"""
