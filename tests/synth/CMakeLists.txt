# SPDX-License-Identifier: GPL-3.0-or-later
# synth tests (filled in by their issue).
