import re, subprocess, sys
def pretty(sexp):
    out=[]; depth=0; i=0; line=""
    tokens=re.findall(r'\(|\)|"(?:[^"\\]|\\.)*"|[^\s()]+', sexp)
    res=""; pending_field=None; first=True
    for t in tokens:
        if t=="(":
            if not first:
                res+="\n"+"  "*depth
            first=False
            if pending_field: res+=pending_field+" "; pending_field=None
            res+="("; depth+=1; need_space=False
        elif t==")":
            res+=")"; depth-=1
        elif t.endswith(":"):
            pending_field=t
        else:
            if res.endswith("("): res+=t
            else: res+=" "+t
    return res
for fn in sys.argv[1:]:
    s=open(fn).read()
    parts=re.split(r"^(={80}\n.*?\n={80}\n)", s, flags=re.M)
    out=parts[0]
    for i in range(1,len(parts),2):
        header=parts[i]; body=parts[i+1]
        src,_=body.split("\n"+"-"*80+"\n",1)
        src=src.strip("\n")
        r=subprocess.run(["/tmp/sexp/target/debug/sexp"],input=src+"\n",capture_output=True,text=True)
        out+=header+"\n"+src+"\n\n"+"-"*80+"\n\n"+pretty(r.stdout.strip())+"\n\n"
    open(fn,"w").write(out)
