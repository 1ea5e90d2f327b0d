"""cell.reach"""
