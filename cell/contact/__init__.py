"""cell.contact"""
