/PROG  CROSS
/ATTR
OWNER		= MNEDITOR;
COMMENT		= "ARIE nonconvex_s";
PROG_SIZE	= 0;
CREATE		= DATE 26-01-01  TIME 00:00:00;
MODIFIED	= DATE 26-01-01  TIME 00:00:00;
FILE_NAME	= ;
VERSION		= 0;
LINE_COUNT	= 96;
MEMORY_SIZE	= 0;
PROTECT		= READ_WRITE;
TCD:  STACK_SIZE	= 0,
      TASK_PRIORITY	= 50,
      TIME_SLICE	= 0,
      BUSY_LAMP_OFF	= 0,
      ABORT_REQUEST	= 0,
      PAUSE_REQUEST	= 0;
DEFAULT_GROUP	= 1,*,*,*,*;
CONTROL_CODE	= 00000000 00000000;
/MN
   1:  !ARIE nonconvex_subspace inser ;
   2:  UFRAME_NUM=1 ;
   3:  UTOOL_NUM=1 ;
   4:  R[150]=0 ;
   5:  !approach above the hole ;
   6:L P[1] 100mm/sec FINE ;
   7:  !tilt 19.2 deg about h151.213 ;
   8:L P[2] 10mm/sec FINE ;
   9:  !slow down 5 mm above ;
  10:L P[3] 100mm/sec FINE ;
  11:  !yaw probe at +-19.2 deg ;
  12:  !probe 1: corner into corner ;
  13:L P[4] 10mm/sec FINE ;
  14:  PR[91]=JPOS ;
  15:  SOFTFLOAT[2] ;
  16:L P[5] 2mm/sec FINE ;
  17:  WAIT 2.00(sec) ;
  18:  FOLLOW UP ;
  19:  PR[90]=JPOS ;
  20:  R[153]=PR[91,6]-PR[90,6] ;
  21:  IF (R[153]>180) THEN ;
  22:  R[153]=R[153]-360 ;
  23:  ENDIF ;
  24:  R[153]=R[153]+360 ;
  25:  IF (R[153]>180) THEN ;
  26:  R[153]=R[153]-360 ;
  27:  ENDIF ;
  28:  SOFTFLOAT END ;
  29:L P[4] 10mm/sec FINE ;
  30:  !probe 2: corner into corner ;
  31:L P[3] 10mm/sec FINE ;
  32:  PR[91]=JPOS ;
  33:  SOFTFLOAT[2] ;
  34:L P[6] 2mm/sec FINE ;
  35:  WAIT 2.00(sec) ;
  36:  FOLLOW UP ;
  37:  PR[90]=JPOS ;
  38:  R[154]=PR[91,6]-PR[90,6] ;
  39:  IF (R[154]>180) THEN ;
  40:  R[154]=R[154]-360 ;
  41:  ENDIF ;
  42:  R[154]=R[154]+360 ;
  43:  IF (R[154]>180) THEN ;
  44:  R[154]=R[154]-360 ;
  45:  ENDIF ;
  46:  SOFTFLOAT END ;
  47:L P[3] 10mm/sec FINE ;
  48:  R[152]=R[153] ;
  49:  R[155]=(ABS[R[152]]) ;
  50:  R[156]=(ABS[R[154]]) ;
  51:  R[156]=R[156]-R[155] ;
  52:  IF (R[156]>0) THEN ;
  53:  R[152]=R[154] ;
  54:  ENDIF ;
  55:  PR[92]=LPOS ;
  56:  PR[92]=PR[92]-PR[92] ;
  57:  PR[92,6]=R[152] ;
  58:  !back above the push, yaw kept ;
  59:L P[3] 10mm/sec FINE Tool_Offset,PR[92] ;
  60:  !soft float on ;
  61:  !float x,y,z cap 20 N ;
  62:  SOFTFLOAT[1] ;
  63:  !stage 1: push to stable point ;
  64:L P[6] 2mm/sec FINE Tool_Offset,PR[92] ;
  65:  !stage 1: rotate back to 0.0 ;
  66:L P[7] 2mm/sec FINE Tool_Offset,PR[92] ;
  67:L P[8] 2mm/sec FINE Tool_Offset,PR[92] ;
  68:L P[9] 2mm/sec FINE Tool_Offset,PR[92] ;
  69:L P[10] 2mm/sec FINE Tool_Offset,PR[92] ;
  70:L P[11] 2mm/sec FINE Tool_Offset,PR[92] ;
  71:L P[12] 2mm/sec FINE Tool_Offset,PR[92] ;
  72:L P[13] 2mm/sec FINE Tool_Offset,PR[92] ;
  73:L P[14] 2mm/sec FINE Tool_Offset,PR[92] ;
  74:L P[15] 2mm/sec FINE Tool_Offset,PR[92] ;
  75:L P[16] 2mm/sec FINE Tool_Offset,PR[92] ;
  76:  !depth check 15.0 mm ;
  77:  FOLLOW UP ;
  78:  PR[90]=LPOS ;
  79:  R[151]=PR[90,3]+15.000 ;
  80:  R[151]=(ABS[R[151]]) ;
  81:  IF R[151]>0.500,JMP LBL[90] ;
  82:  !soft float off ;
  83:  SOFTFLOAT END ;
  84:  R[150]=1 ;
  85:  END ;
  86:  LBL[90:ARIE FAILED] ;
  87:  !error: stop condition failed ;
  88:  FOLLOW UP ;
  89:  SOFTFLOAT END ;
  90:  PR[90]=LPOS ;
  91:  PR[90,3]=PR[90,3]+30.000 ;
  92:L PR[90] 10mm/sec FINE ;
  93:L P[1] 20mm/sec FINE ;
  94:  R[150]=2 ;
  95:  MESSAGE[ARIE INSERT FAILED] ;
  96:  ABORT ;
/POS
P[1]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.872  mm,	Y =    -1.417  mm,	Z =    50.000  mm,
	W =      .000 deg,	P =      .000 deg,	R =      .000 deg
};
P[2]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.872  mm,	Y =    -1.417  mm,	Z =    50.000  mm,
	W =   -16.972 deg,	P =     9.112 deg,	R =    -1.362 deg
};
P[3]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.872  mm,	Y =    -1.417  mm,	Z =     7.094  mm,
	W =   -16.972 deg,	P =     9.112 deg,	R =    -1.362 deg
};
P[4]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =      .729  mm,	Y =     1.496  mm,	Z =     7.094  mm,
	W =    16.972 deg,	P =    -9.112 deg,	R =    -1.362 deg
};
P[5]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.049  mm,	Y =     -.089  mm,	Z =      .167  mm,
	W =    16.972 deg,	P =    -9.112 deg,	R =    -1.362 deg
};
P[6]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =      .049  mm,	Y =      .090  mm,	Z =      .167  mm,
	W =   -16.972 deg,	P =     9.112 deg,	R =    -1.362 deg
};
P[7]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =      .043  mm,	Y =      .078  mm,	Z =      .025  mm,
	W =   -15.250 deg,	P =     8.224 deg,	R =    -1.103 deg
};
P[8]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =      .027  mm,	Y =      .049  mm,	Z =     -.197  mm,
	W =   -13.536 deg,	P =     7.328 deg,	R =     -.871 deg
};
P[9]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =      .013  mm,	Y =      .023  mm,	Z =     -.437  mm,
	W =   -11.828 deg,	P =     6.426 deg,	R =     -.666 deg
};
P[10]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =      .000  mm,	Y =      .000  mm,	Z =     -.702  mm,
	W =   -10.127 deg,	P =     5.519 deg,	R =     -.489 deg
};
P[11]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.010  mm,	Y =     -.019  mm,	Z =    -1.009  mm,
	W =    -8.431 deg,	P =     4.606 deg,	R =     -.340 deg
};
P[12]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.019  mm,	Y =     -.034  mm,	Z =    -1.386  mm,
	W =    -6.740 deg,	P =     3.690 deg,	R =     -.217 deg
};
P[13]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.025  mm,	Y =     -.046  mm,	Z =    -1.905  mm,
	W =    -5.052 deg,	P =     2.770 deg,	R =     -.122 deg
};
P[14]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.017  mm,	Y =     -.031  mm,	Z =    -1.905  mm,
	W =    -3.366 deg,	P =     1.848 deg,	R =     -.054 deg
};
P[15]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =     -.008  mm,	Y =     -.015  mm,	Z =    -1.905  mm,
	W =    -1.683 deg,	P =      .924 deg,	R =     -.014 deg
};
P[16]{
   GP1:
	UF : 1, UT : 1,		CONFIG : 'N U T, 0, 0, 0',
	X =      .000  mm,	Y =      .000  mm,	Z =   -16.000  mm,
	W =      .000 deg,	P =      .000 deg,	R =      .000 deg
};
/END
