#!/bin/sh
echo my own submit script
